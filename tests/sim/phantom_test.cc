// Paper Sec. VII-C, Fig. 7: the decision-theoretic MPC reacts more
// comfortably than the conventional MPC to a detection of uncertain existence,
// without compromising safety.

#include <string>

#include <gtest/gtest.h>

#include "sim/closed_loop_test_util.h"

namespace dtmpc {
namespace {

struct PhantomRuns {
  RunResult dt;
  RunResult conventional;
};

PhantomRuns run_both(const std::string& scenario) {
  PhantomRuns runs{testing::run_planner(scenario, "dt"),
                   testing::run_planner(scenario, "conventional")};
  for (const RunResult* run : {&runs.dt, &runs.conventional}) {
    EXPECT_EQ(run->summary.collisions, 0);
    EXPECT_EQ(run->summary.solver_failures, 0);
    // The Z-plan stays feasible on the committed segment (solver tolerance).
    EXPECT_GE(run->summary.min_z_plan_margin_m, -1e-3);
  }
  return runs;
}

TEST(PhantomTest, ClearedDetectionDecisionTheoreticBrakesLessAndKeepsMoreSpeed) {
  const PhantomRuns runs = run_both("phantom_cleared");
  EXPECT_LT(runs.dt.summary.max_decel_mps2, runs.conventional.summary.max_decel_mps2);
  EXPECT_GT(runs.dt.summary.min_speed_mps, runs.conventional.summary.min_speed_mps);
}

// Deviation from the paper's Fig. 7b, reported in docs/results.md: with a
// detection that persists, both planners are held by the same Z-plan chance
// constraint (stop before the object under a_b); DT-MPC defers braking while
// the "no object" branch carries weight 0.5 and then brakes slightly harder
// (about 7 %) than the conventional planner, while keeping a higher minimum
// speed. The test pins down exactly that, so a regression either way shows.
TEST(PhantomTest, PersistentDetectionDecisionTheoreticKeepsMoreSpeedAtSimilarPeakBraking) {
  const PhantomRuns runs = run_both("phantom_persistent");
  EXPECT_GT(runs.dt.summary.min_speed_mps, runs.conventional.summary.min_speed_mps);
  EXPECT_LT(runs.dt.summary.max_decel_mps2, 1.15 * runs.conventional.summary.max_decel_mps2);
  EXPECT_GT(runs.dt.summary.distance_travelled_m, runs.conventional.summary.distance_travelled_m);
}

TEST(PhantomTest, DecisionTheoreticPlansTwoWeightedBranchesWhileTheDetectionIsUnresolved) {
  // The perception resolves the detection (as a phantom) at the scenario's
  // resolved_at_s: every replan before it weighs both hypotheses 0.5 / 0.5,
  // every replan after it plans the one remaining branch.
  const Scenario scenario = load_scenario("phantom_cleared");
  double resolved_at_s = -1.0;
  for (const AgentSpec& a : scenario.agents) {
    if (!a.real && a.resolved_at_s) resolved_at_s = *a.resolved_at_s;
  }
  ASSERT_GT(resolved_at_s, 0.0) << "phantom_cleared has no phantom that gets resolved";
  const RunResult dt = testing::run_planner("phantom_cleared", "dt");
  int before = 0, after = 0;
  for (const PlannerStep& step : dt.steps) {
    SCOPED_TRACE("replan at " + std::to_string(step.time_s) + " s");
    if (step.time_s < resolved_at_s) {
      ASSERT_EQ(step.plan.num_branches(), 2);
      EXPECT_NEAR(step.plan.weights[0], 0.5, 1e-9);
      EXPECT_NEAR(step.plan.weights[1], 0.5, 1e-9);
      ++before;
    } else {
      ASSERT_EQ(step.plan.num_branches(), 1);
      EXPECT_EQ(step.plan.weights[0], 1.0);
      ++after;
    }
  }
  // Both phases occur in the run (the first replan is at 0 s).
  EXPECT_GE(before, 1);
  EXPECT_GE(after, 1);
}

}  // namespace
}  // namespace dtmpc
