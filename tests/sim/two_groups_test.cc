// Paper Sec. VII-B, appendix Figs. 10-11: with two obstacle groups of which
// only one exists, the motion is optimised for both maneuvers on the shared
// prefix and keeps a safe distance from every obstacle there.

#include <cmath>

#include <gtest/gtest.h>

#include "sim/closed_loop_test_util.h"

namespace dtmpc {
namespace {

struct TwoGroupsCase {
  std::string scenario;
  bool noise_free;
};

std::string case_name(const ::testing::TestParamInfo<TwoGroupsCase>& info) {
  return info.param.scenario + (info.param.noise_free ? "_noise_free" : "_noisy");
}

class TwoGroupsTest : public ::testing::TestWithParam<TwoGroupsCase> {};

TEST_P(TwoGroupsTest, SharedPrefixIsIdenticalAndSafeAndTheRealGroupIsNotHit) {
  const TwoGroupsCase& c = GetParam();
  std::vector<std::string> overrides;
  if (c.noise_free) {
    overrides = {"sensor.sigma_position_m=0", "sensor.sigma_speed_mps=0",
                 "sensor.ego_sigma_position_m=0", "sensor.ego_sigma_speed_mps=0"};
  }
  const RunResult run = testing::run_planner(c.scenario, "dt", overrides);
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
        for (int x = 0; x < plan.branches[0].nx; ++x) {
          ASSERT_EQ(plan.state(0, i)[x], plan.state(m, i)[x]) << "stage " << i;
        }
      }
    }
    // Every obstacle of both groups is kept outside its enlarged ellipse on
    // 0..2k (eq:collision_ellipse). With exact perception this holds on every
    // support point to 2 % of the normalised distance D (a few cm: where the
    // two groups' obstacles squeeze the shared prefix the exact-penalty slack
    // trades a little clearance against the branches' costs). With measurement noise a
    // replan can see an obstacle displaced next to stages that an earlier
    // solve committed (1..k) or that one input cannot move (k+1..2k); the
    // soft rows then report the violation, bounded here, and the true
    // obstacle is never touched (collisions above, D well above 0).
    const int two_k = plan.layout.safety_end();
    for (const SafetyRow& row : step.evaluation.safety_rows) {
      if (row.family != ConstraintFamily::kCollision) continue;
      const double tolerance = c.noise_free ? 0.02 : (row.stage == two_k ? 0.05 : 0.15);
      EXPECT_LE(row.value, tolerance)
          << "t = " << step.time_s << " stage " << row.stage << " " << row.label;
    }
    EXPECT_GT(step.evaluation.min_collision_distance, c.noise_free ? 0.98 : 0.8)
        << "t = " << step.time_s;
  }
  EXPECT_GT(two_branch_steps, 0);
  // The ego gets past every obstacle of both groups: the farthest lies 85 m
  // (S-shape) / 71.4 m (corner) ahead of the start along the route.
  const double farthest_m = c.scenario == "s_shape_two_groups" ? 85.0 : 71.4;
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
                         ::testing::Values(TwoGroupsCase{"s_shape_two_groups", false},
                                           TwoGroupsCase{"s_shape_two_groups", true},
                                           TwoGroupsCase{"corner_180_two_groups", false},
                                           TwoGroupsCase{"corner_180_two_groups", true}),
                         case_name);

}  // namespace
}  // namespace dtmpc
