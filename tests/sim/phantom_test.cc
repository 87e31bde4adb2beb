// Paper Sec. VII-C, Fig. 7: the decision-theoretic MPC reacts more
// comfortably than the conventional MPC to a detection of uncertain existence,
// without compromising safety.

#include <gtest/gtest.h>

#include "sim/closed_loop_test_util.h"

namespace dtmpc {
namespace {

class PhantomTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PhantomTest, DecisionTheoreticBrakesLessAndKeepsMoreSpeedWithoutCollision) {
  const RunResult dt = testing::run_planner(GetParam(), "dt");
  const RunResult conv = testing::run_planner(GetParam(), "conventional");
  EXPECT_EQ(dt.summary.collisions, 0);
  EXPECT_EQ(conv.summary.collisions, 0);
  EXPECT_EQ(dt.summary.solver_failures, 0);
  EXPECT_EQ(conv.summary.solver_failures, 0);
  EXPECT_LT(dt.summary.max_decel_mps2, conv.summary.max_decel_mps2)
      << "DT " << dt.summary.max_decel_mps2 << " vs conventional " << conv.summary.max_decel_mps2;
  EXPECT_GT(dt.summary.min_speed_mps, conv.summary.min_speed_mps)
      << "DT " << dt.summary.min_speed_mps << " vs conventional " << conv.summary.min_speed_mps;
  // Both keep the Z-plan feasible on the committed segment (solver tolerance).
  EXPECT_GE(dt.summary.min_z_plan_margin_m, -1e-3);
  EXPECT_GE(conv.summary.min_z_plan_margin_m, -1e-3);
}

TEST(PhantomTest, DecisionTheoreticPlansTwoWeightedBranchesWhileTheDetectionIsUnresolved) {
  const RunResult dt = testing::run_planner("phantom_cleared", "dt");
  ASSERT_FALSE(dt.steps.empty());
  const PlannerStep& first = dt.steps.front();
  ASSERT_EQ(first.plan.num_branches(), 2);
  EXPECT_NEAR(first.plan.weights[0], 0.5, 1e-9);
  EXPECT_NEAR(first.plan.weights[1], 0.5, 1e-9);
  // After the detection is resolved (0.3 s) only one branch remains.
  EXPECT_EQ(dt.steps[1].plan.num_branches(), 1);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, PhantomTest,
                         ::testing::Values("phantom_cleared", "phantom_persistent"));

}  // namespace
}  // namespace dtmpc
