// Paper Sec. VII-B, appendix Figs. 10-11: with two obstacle groups of which
// only one exists, the motion is optimised for both maneuvers on the shared
// prefix and keeps a safe distance from every obstacle there.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/closed_loop_test_util.h"

namespace dtmpc {
namespace {

class TwoGroupsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TwoGroupsTest, SharedPrefixIsIdenticalAndSafeAndTheRealGroupIsNotHit) {
  const RunResult run = testing::run_planner(GetParam(), "dt");
  EXPECT_EQ(run.summary.collisions, 0);
  EXPECT_EQ(run.summary.solver_failures, 0);
  int two_branch_steps = 0;
  for (const PlannerStep& step : run.steps) {
    ASSERT_TRUE(step.solved) << "t = " << step.time_s << ": " << step.note;
    const Plan& plan = step.plan;
    if (plan.num_branches() == 2) ++two_branch_steps;
    // The C segment (and the pinned one) is one motion for both maneuvers.
    for (int m = 1; m < plan.num_branches(); ++m) {
      for (int i = 0; i <= plan.layout.safety_end(); ++i) {
        for (int c = 0; c < plan.branches[0].nx; ++c) {
          ASSERT_EQ(plan.state(0, i)[c], plan.state(m, i)[c]) << "stage " << i;
        }
      }
    }
    // Every obstacle of both groups is kept outside its enlarged ellipse on
    // 0..2k (eq:collision_ellipse). Stages 1..k were committed by an earlier
    // solve and k+1 is one input away, so a jump of the noisy obstacle
    // measurement can push them inside the enlargement; the soft row then
    // reports the violation (bounded here), while the end of the C segment,
    // 2k, must hold to 0.5 % of the normalised distance (exact-penalty slack). The true obstacle is never touched
    // (summary.collisions above, D well above the unenlarged contour).
    const int two_k = plan.layout.safety_end();
    for (const SafetyRow& row : step.evaluation.safety_rows) {
      if (row.family != ConstraintFamily::kCollision) continue;
      const double tolerance = row.stage == two_k ? 5e-3 : 0.15;
      EXPECT_LE(row.value, tolerance)
          << "t = " << step.time_s << " stage " << row.stage << " " << row.label;
    }
    EXPECT_GT(step.evaluation.min_collision_distance, 0.8) << "t = " << step.time_s;
  }
  EXPECT_GT(two_branch_steps, 0);
  // The ego gets past every obstacle of both groups: the farthest lies 85 m
  // (S-shape) / 63 m (corner) ahead of the start along the route.
  const double farthest_m = GetParam() == "s_shape_two_groups" ? 85.0 : 63.0;
  EXPECT_GT(run.summary.distance_travelled_m, farthest_m + 2.0);
}

TEST(TwoGroupsTest, BranchesDivergeAfterTheSharedPrefix) {
  const RunResult run = testing::run_planner("s_shape_two_groups", "dt");
  double max_divergence = 0.0;
  for (const PlannerStep& step : run.steps) {
    if (step.plan.num_branches() != 2) continue;
    const int N = step.plan.layout.num_steps;
    const double* a = step.plan.state(0, N);
    const double* b = step.plan.state(1, N);
    max_divergence = std::max(max_divergence, std::hypot(a[0] - b[0], a[1] - b[1]));
  }
  EXPECT_GT(max_divergence, 1.0) << "the two maneuvers never diverge";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, TwoGroupsTest,
                         ::testing::Values("s_shape_two_groups", "corner_180_two_groups"));

}  // namespace
}  // namespace dtmpc
