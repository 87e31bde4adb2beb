// Fault injection in the closed loop: NaN/Inf measurements, an
// object inside the ego, an indefinite covariance, a dropped frame, an
// exhausted time budget, a backend that throws or returns garbage. Every run
// must go on to its end, and every executed tick must either follow a
// committed plan with a feasible Z-plan or be a fallback whose failed replan
// says why (the property the loop promises, sim/closed_loop.h).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/faults.h"

namespace dtmpc {
namespace {

/// The property, checked tick by tick: the inputs of the k ticks after replan
/// j are the C segment of replan j - 1 when it committed a plan (accepted, or
/// the previous plan's continuation; the steady hold before replan 0), else
/// the Z-plan.
void expect_every_tick_accounted_for(const RunResult& run) {
  const int k = run.config.ocp.pinned_steps;
  for (int t = 0; t < static_cast<int>(run.ticks.size()); ++t) {
    const Tick& tick = run.ticks[t];
    const int j = t / k;
    ASSERT_LT(j, static_cast<int>(run.steps.size()));
    for (double v : tick.ego) ASSERT_TRUE(std::isfinite(v)) << "tick " << t;
    if (j == 0) {
      EXPECT_FALSE(tick.fallback) << "tick " << t;
      continue;
    }
    const PlannerStep& source = run.steps[j - 1];
    if (tick.fallback) {
      EXPECT_FALSE(source.committed()) << "tick " << t << " falls back after a committed replan";
      EXPECT_FALSE(source.note.empty()) << "tick " << t << ": the failed replan gives no reason";
    } else {
      EXPECT_TRUE(source.committed()) << "tick " << t << " executes a rejected plan";
      EXPECT_GE(source.evaluation.z_plan_margin_m, -1e-6)
          << "tick " << t << " executes a plan whose Z-plan is infeasible";
      EXPECT_TRUE(std::isfinite(source.evaluation.total_cost)) << "tick " << t;
    }
  }
}

// The budget in iterations: no replan of a loaded machine runs late (which would add fallbacks
// the faults did not cause).
Scenario short_phantom() {
  return load_scenario("phantom_cleared", {"loop.duration_s=3.0", "solver.time_budget_s=2.0",
                                           "solver.budget_mode=iterations"});
}

TEST(FaultInjection, WithoutFaultsEveryTickIsAccountedFor) {
  const Scenario sc = short_phantom();
  const RunResult run = run_closed_loop(sc);
  EXPECT_EQ(run.summary.solver_failures, 0);
  expect_every_tick_accounted_for(run);
}

class EachFault : public ::testing::TestWithParam<Fault> {};

TEST_P(EachFault, EndsInALoggedFallbackAndTheRunGoesOn) {
  const Scenario sc = short_phantom();
  // Replans 1, 4, 7: accepted plans before and between the faults.
  const RunResult run = run_closed_loop(sc, {}, {}, fault_hooks(sc, {{GetParam(), 1, 3}}));
  const int total =
      static_cast<int>(std::llround(sc.config.loop.duration_s / sc.config.ocp.sample_time_s));
  ASSERT_EQ(static_cast<int>(run.ticks.size()), total) << "the run stopped early";
  // A fault of the solve leaves the perception usable: the previous plan's continuation is
  // re-checked against it and goes on. A fault of the perception (or a planner that throws)
  // leaves nothing to re-check against: the Z-plan.
  const Fault f = GetParam();
  const bool continues =
      f == Fault::kBudgetExhausted || f == Fault::kBackendGarbage || f == Fault::kBackendWildPoint;
  int faulted = 0;
  for (int j = 1; j < static_cast<int>(run.steps.size()); j += 3) {
    const PlannerStep& s = run.steps[j];
    ++faulted;
    EXPECT_FALSE(s.solved) << "replan " << j << " accepted despite " << to_string(f);
    EXPECT_FALSE(s.note.empty()) << "replan " << j;
    EXPECT_EQ(s.continued, continues) << "replan " << j << ": " << s.note;
  }
  EXPECT_EQ(faulted, 3);
  if (continues) {
    EXPECT_EQ(run.summary.fallback_steps, 0);
    EXPECT_EQ(run.summary.continued_replans, 3);
  } else {
    EXPECT_GT(run.summary.fallback_steps, 0);
  }
  // The replans between the faults are accepted again.
  EXPECT_TRUE(run.steps[3].solved) << run.steps[3].note;
  EXPECT_TRUE(run.steps[6].solved) << run.steps[6].note;
  expect_every_tick_accounted_for(run);
  // Solve-time statistics are over the solves that ran: a fault that skips the solver is no
  // 0 ms solve (the interpolated median of the solves that ran, as the summary defines it).
  std::vector<double> ms;
  int skipped = 0;
  for (const PlannerStep& s : run.steps) {
    if (s.summary.ran()) {
      ms.push_back(s.summary.wall_time_s * 1e3);
    } else {
      ++skipped;
    }
  }
  ASSERT_GE(ms.size(), 2u);
  std::sort(ms.begin(), ms.end());
  const double pos = 0.5 * (ms.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const double median = ms[lo] + (pos - lo) * (ms[std::min(lo + 1, ms.size() - 1)] - ms[lo]);
  EXPECT_DOUBLE_EQ(run.summary.solve_ms_median, median) << skipped << " solves skipped";
  EXPECT_DOUBLE_EQ(run.summary.solve_ms_max, ms.back());
}

INSTANTIATE_TEST_SUITE_P(Faults, EachFault, ::testing::ValuesIn(all_faults()),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(FaultInjection, NamesRoundTripAndUnknownNamesAreRefused) {
  for (Fault f : all_faults()) EXPECT_EQ(parse_fault(to_string(f)), f);
  EXPECT_THROW(parse_fault("cosmic_ray"), std::invalid_argument);
}

}  // namespace
}  // namespace dtmpc
