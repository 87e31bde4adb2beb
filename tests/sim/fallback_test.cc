// A solver failure is a status, never a crash: the planner falls back to the
// previous plan's committed segment and then its Z-plan (full braking).

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dtmpc/environment/perception.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/solvers/backend_registry.h"

#include "sim/closed_loop_test_util.h"

namespace dtmpc {
namespace {

TEST(Fallback, ZeroTimeBudgetEndsInFullBrakingWithoutCrash) {
  const Scenario scenario = load_scenario("phantom_cleared", {"solver.time_budget_s=0.0"});
  const RunResult run = run_closed_loop(scenario);
  ASSERT_FALSE(run.steps.empty());
  for (const PlannerStep& step : run.steps) {
    EXPECT_FALSE(step.solved);
    EXPECT_EQ(step.summary.status, SolveStatus::kTimeLimit);
  }
  EXPECT_EQ(run.summary.deadline_misses, run.summary.replans);
  EXPECT_EQ(run.summary.solver_failures, 0);
  // After the initially committed k inputs, everything is the Z-plan.
  const int k = scenario.config.ocp.pinned_steps;
  EXPECT_EQ(run.summary.fallback_steps, static_cast<int>(run.ticks.size()) - k);
  EXPECT_NEAR(run.summary.max_decel_mps2, scenario.config.ocp.ego_stop.decel_mps2, 1e-9);
  EXPECT_NEAR(run.ticks.back().ego[3], 0.0, 1e-9) << "the Z-plan brings the ego to a stop";
  EXPECT_EQ(run.summary.collisions, 0);
}

TEST(Fallback, NonFiniteMeasurementIsAnInvalidProblemNotACrash) {
  const Scenario scenario = load_scenario("phantom_cleared");
  Planner planner(scenario, make_solver("ipopt", backend_options(scenario.config)));
  std::vector<double> x0(planner.state_dim(), 0.0);
  x0[3] = 10.0;
  std::vector<double> pinned(scenario.config.ocp.pinned_steps * Planner::input_dim(), 0.0);
  Perception perception;
  x0[1] = std::numeric_limits<double>::quiet_NaN();
  PlannerStep step;
  ASSERT_NO_THROW(step = planner.replan(0.0, x0, pinned, perception));
  EXPECT_FALSE(step.solved);
  EXPECT_EQ(step.summary.status, SolveStatus::kInvalidProblem);
  x0[1] = 0.0;
  pinned[1] = std::numeric_limits<double>::infinity();
  ASSERT_NO_THROW(step = planner.replan(0.0, x0, pinned, perception));
  EXPECT_FALSE(step.solved);
  EXPECT_EQ(step.summary.status, SolveStatus::kInvalidProblem);
  EXPECT_FALSE(planner.last_plan().has_value());
}

TEST(Fallback, FailedReplanMidRunKeepsTheCommittedSegmentThenBrakes) {
  // A tiny iteration limit makes replans fail (max_iterations) whenever the
  // warm start is not already optimal; the run must still complete safely.
  const Scenario scenario = load_scenario(
      "follow_drive",
      {"solver.max_iterations=1", "solver.time_budget_s=2.0", "solver.budget_mode=iterations"});
  const RunResult run = run_closed_loop(scenario);
  EXPECT_GT(run.summary.solver_failures, 0);
  EXPECT_GT(run.summary.fallback_steps, 0);
  EXPECT_EQ(run.summary.collisions, 0);
  for (const Tick& t : run.ticks) {
    ASSERT_TRUE(std::isfinite(t.ego[0]) && std::isfinite(t.ego[3]));
    if (t.fallback) {
      EXPECT_LE(t.accel_mps2, 0.0);
    }
  }
}

TEST(Fallback, ReplansStoppedByTheIterationLimitHandTheirIterateToTheNextReplan) {
  // Five iterations are too few for the first replans of the corner (before
  // the change every replan failed, each starting from the same stale plan).
  // A replan that stops at the limit is not executed, but its last iterate
  // (shifted by k) warm-starts the next one, so the replans catch up.
  const Scenario scenario = load_scenario(
      "corner_180_two_groups",
      {"solver.max_iterations=5", "solver.time_budget_s=2.0", "solver.budget_mode=iterations"});
  const RunResult run = run_closed_loop(scenario);
  ASSERT_GT(run.summary.replans, 20);
  int failed = 0, recovered = 0, first_accepted = -1;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const PlannerStep& step = run.steps[i];
    if (!step.solved) {
      ++failed;
      EXPECT_EQ(step.summary.status, SolveStatus::kMaxIterations) << "t = " << step.time_s;
    } else {
      if (first_accepted < 0) first_accepted = static_cast<int>(i);
      if (i > 0 && !run.steps[i - 1].solved) ++recovered;
    }
  }
  EXPECT_GT(failed, 0) << "the limit must bite for this test to mean anything";
  EXPECT_GT(recovered, 0);
  // The cold start fails; the iterates catch up within a few replans. (Later, where a failed
  // replan's previous plan continues, the ego keeps its speed through the corner and five
  // iterations are not always enough: about half the replans fail, none collides.)
  EXPECT_GE(first_accepted, 1);
  EXPECT_LE(first_accepted, 8);
  EXPECT_LT(failed, 2 * run.summary.replans / 3);
  EXPECT_EQ(run.summary.collisions, 0);
}

}  // namespace
}  // namespace dtmpc
