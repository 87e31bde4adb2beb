// The budget modes of the closed loop (SolverOptions::budget_mode): in the
// iterations mode a run reads no clock that could change its outcome, so it
// reproduces on any machine under any load; a budget that runs out is a
// deadline miss, counted apart from other solver failures.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {
namespace {

RunResult run(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), {"solver.budget_mode=iterations", "loop.duration_s=4"});
  return run_closed_loop(load_scenario("phantom_cleared", overrides));
}

void expect_same_run(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  for (size_t i = 0; i < a.ticks.size(); ++i) {
    ASSERT_EQ(a.ticks[i].ego, b.ticks[i].ego) << "tick " << i;
    ASSERT_EQ(a.ticks[i].accel_mps2, b.ticks[i].accel_mps2) << "tick " << i;
  }
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].summary.iterations, b.steps[i].summary.iterations) << "replan " << i;
    EXPECT_EQ(a.steps[i].summary.status, b.steps[i].summary.status) << "replan " << i;
    EXPECT_EQ(a.steps[i].solved, b.steps[i].solved) << "replan " << i;
  }
  // The summary without its wall-clock timings is the same document.
  nlohmann::json sa = summary_to_json(a.summary), sb = summary_to_json(b.summary);
  sa.erase("solve_ms");
  sb.erase("solve_ms");
  EXPECT_EQ(sa, sb);
}

TEST(BudgetMode, IterationsModeReadsNoClock) {
  // 100 iterations per replan, once as 0.1 ms at 1e6 iterations/s and once
  // as 1 s at 100/s. No machine replans in 0.1 ms of wall-clock time (in the
  // wall_clock mode every replan would miss its deadline), so identical runs
  // show that no clock decided anything.
  const RunResult fast = run({"solver.time_budget_s=1e-4", "ipopt.iterations_per_s=1e6"});
  const RunResult slow = run({"solver.time_budget_s=1", "ipopt.iterations_per_s=100"});
  ASSERT_GT(fast.summary.replans, 5);
  EXPECT_EQ(fast.summary.deadline_misses, 0);
  EXPECT_EQ(fast.summary.solver_failures, 0);
  // (The first replan has loop.initial_time_budget_s, capped by max_iterations.)
  for (size_t i = 1; i < fast.steps.size(); ++i) EXPECT_EQ(fast.steps[i].iteration_budget, 100);
  expect_same_run(fast, slow);
}

TEST(BudgetMode, AnExhaustedIterationBudgetIsADeadlineMiss) {
  // 2 iterations per replan (0.2 s at 10 iterations/s) are too few for the
  // cold first replans: they stop at the budget, are not executed and count
  // as deadline misses, not as solver failures.
  const RunResult r = run({"ipopt.iterations_per_s=10"});
  ASSERT_GT(r.summary.replans, 5);
  int stopped = 0;
  for (const PlannerStep& s : r.steps) {
    if (s.summary.status != SolveStatus::kTimeLimit) continue;
    ++stopped;
    EXPECT_TRUE(s.deadline_missed);
    EXPECT_FALSE(s.solved);
    EXPECT_EQ(s.summary.iterations, s.iteration_budget);
    if (&s != &r.steps.front()) {
      EXPECT_EQ(s.iteration_budget, 2);
    }
    EXPECT_EQ(step_to_json(s, 5).at("deadline_missed"), true);
  }
  EXPECT_GT(stopped, 0);
  EXPECT_EQ(r.summary.time_limit_replans, stopped);
  EXPECT_EQ(r.summary.deadline_misses, stopped);
  EXPECT_EQ(r.summary.late_replans, 0);  // no wall-clock deadline in this mode
  EXPECT_EQ(summary_to_json(r.summary).at("deadline_misses"), stopped);
  // The same run again is the same run.
  expect_same_run(r, run({"ipopt.iterations_per_s=10"}));
}

TEST(BudgetMode, EachBackendIsBudgetedAtItsOwnRate) {
  // The iteration budget is floor(time_budget_s * the solving backend's rate): 0.2 s at
  // ipopt.iterations_per_s = 10 is 2 iterations, at riccati_ipm.iterations_per_s = 40 is 8; a
  // backend's section is read only when that backend solves.
  const std::vector<std::string> rates = {"ipopt.iterations_per_s=10",
                                          "riccati_ipm.iterations_per_s=40"};
  std::vector<std::string> o = rates;
  o.push_back("solver.budget_mode=iterations");
  const Scenario ipopt = load_scenario("phantom_cleared", o);
  o.push_back("loop.solver=\"riccati_ipm\"");
  const Scenario riccati = load_scenario("phantom_cleared", o);
  EXPECT_EQ(solve_options(ipopt.config).iterations_per_s, 10.0);
  EXPECT_EQ(solve_options(riccati.config).iterations_per_s, 40.0);
  EXPECT_EQ(solve_options(ipopt.config).iteration_budget(), 2);
  EXPECT_EQ(solve_options(riccati.config).iteration_budget(), 8);
  // The shipped defaults: Ipopt at its reference rate, every backend at its own.
  const Scenario shipped = load_scenario("phantom_cleared", {"loop.solver=\"riccati_ipm\""});
  EXPECT_EQ(iterations_per_s(shipped.config), RiccatiIpmOptions{}.iterations_per_s);
  EXPECT_EQ(load_scenario("phantom_cleared").config.ipopt.iterations_per_s,
            IpoptOptions{}.iterations_per_s);

  // In closed loop every replan records the budget of its backend's rate, and the backend
  // with the higher rate gets the more iterations: fewer of its replans stop at the budget.
  std::vector<std::string> slow = rates, fast = rates;
  slow.push_back("loop.solver=\"riccati_ipm\"");
  fast.push_back("loop.solver=\"riccati_ipm\"");
  slow.push_back("riccati_ipm.iterations_per_s=10");  // 2 iterations, like Ipopt's above
  const RunResult at_2 = run(slow);
  const RunResult at_8 = run(fast);
  ASSERT_GT(at_2.summary.replans, 5);
  ASSERT_EQ(at_2.summary.replans, at_8.summary.replans);
  const double first_budget_s = at_2.steps.front().time_budget_s;
  EXPECT_EQ(at_2.steps.front().iteration_budget, int(std::floor(first_budget_s * 10)));
  EXPECT_EQ(at_8.steps.front().iteration_budget, int(std::floor(first_budget_s * 40)));
  for (size_t i = 1; i < at_2.steps.size(); ++i) {
    EXPECT_EQ(at_2.steps[i].iteration_budget, 2) << "replan " << i;
    EXPECT_EQ(at_8.steps[i].iteration_budget, 8) << "replan " << i;
    EXPECT_LE(at_2.steps[i].summary.iterations, 2) << "replan " << i;
    EXPECT_LE(at_8.steps[i].summary.iterations, 8) << "replan " << i;
  }
  EXPECT_GT(at_2.summary.time_limit_replans, at_8.summary.time_limit_replans);
  EXPECT_GT(at_8.summary.replans - at_8.summary.deadline_misses - at_8.summary.solver_failures,
            at_2.summary.replans - at_2.summary.deadline_misses - at_2.summary.solver_failures);
  // The run log records the budget: each replan's iteration_budget and the rates in the config.
  EXPECT_EQ(step_to_json(at_8.steps[1], 5).at("solver").at("iteration_budget"), 8);
  EXPECT_EQ(step_to_json(at_8.steps[1], 5).at("solver").at("name"), "riccati_ipm");
}

TEST(BudgetMode, WallClockDeadlineMissesAreCountedApart) {
  // A zero budget ends every solve at once with time_limit: all replans miss
  // their deadline and none is a solver failure.
  const RunResult r = run_closed_loop(
      load_scenario("phantom_cleared", {"solver.time_budget_s=0", "loop.duration_s=2"}));
  ASSERT_GT(r.summary.replans, 0);
  EXPECT_EQ(r.summary.deadline_misses, r.summary.replans);
  EXPECT_EQ(r.summary.time_limit_replans, r.summary.replans);
  EXPECT_EQ(r.summary.solver_failures, 0);
}

}  // namespace
}  // namespace dtmpc
