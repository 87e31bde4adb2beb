// Paper Sec. VII-A (limited field of view) and VII-D (rule-violating vehicle).

#include <map>

#include <gtest/gtest.h>

#include "sim/closed_loop_test_util.h"

namespace dtmpc {
namespace {

TEST(LimitedFovIntersection, ZPlanStaysFeasibleAndShorterRangesBrakeHarder) {
  std::map<int, double> peak_decel;
  for (int range : {20, 30, 50, 70}) {
    const RunResult run = testing::run_scenario("limited_fov_intersection",
                                                {"sensor.range_m=" + std::to_string(range)});
    EXPECT_EQ(run.summary.collisions, 0) << range << " m";
    EXPECT_EQ(run.summary.solver_failures, 0) << range << " m";
    for (const PlannerStep& step : run.steps) {
      EXPECT_GE(step.evaluation.z_plan_margin_m, -1e-3)
          << "range " << range << " m, t = " << step.time_s << " s";
    }
    peak_decel[range] = run.summary.max_decel_mps2;
    // The ego gets through the intersection (merge point at s = 100 m).
    EXPECT_GT(run.ticks.back().s_m, 110.0) << range << " m";
  }
  EXPECT_GT(peak_decel[20], peak_decel[70])
      << "20 m: " << peak_decel[20] << ", 70 m: " << peak_decel[70];
  EXPECT_GE(peak_decel[20], peak_decel[30] - 0.05);
  EXPECT_GE(peak_decel[30], peak_decel[50] - 0.05);
}

TEST(TIntersectionRuleViolation, SlowsWhileCrossingIsLikelyThenReleasesAndPasses) {
  const RunResult run = testing::run_planner("t_intersection_rule_violation", "dt");
  EXPECT_EQ(run.summary.collisions, 0);
  EXPECT_EQ(run.summary.solver_failures, 0);
  // Find the window where the crossing probability is high (yield branch weight).
  double first_high = -1.0, last_stop = -1.0;
  for (const PlannerStep& step : run.steps) {
    double w_yield = 0.0;
    for (const ManeuverBranch& b : step.scene.maneuvers) {
      if (b.name == "yield") w_yield = b.weight;
    }
    if (w_yield > 0.5 && first_high < 0.0) first_high = step.time_s;
    if (step.scene.yield_stop_s) last_stop = step.time_s;
  }
  ASSERT_GE(first_high, 0.0) << "the crossing probability never became high";
  ASSERT_GE(last_stop, first_high);
  // The ego slowed down after the probability rose ...
  double v_at_high = 0.0, v_min_after = 1e9;
  for (const Tick& t : run.ticks) {
    if (t.time_s <= first_high + 1e-9) v_at_high = t.ego[3];
    if (t.time_s > first_high && t.time_s <= last_stop + 1.0)
      v_min_after = std::min(v_min_after, t.ego[3]);
  }
  EXPECT_LT(v_min_after, v_at_high - 2.0) << "no slow-down while crossing was likely";
  // ... the stop constraint was released before the end, and the ego passed
  // the merge point (s = 70 m) afterwards, accelerating again.
  EXPECT_LT(last_stop, run.ticks.back().time_s - 1.0);
  EXPECT_GT(run.ticks.back().s_m, 80.0);
  EXPECT_GT(run.ticks.back().ego[3], v_min_after + 1.0);
}

}  // namespace
}  // namespace dtmpc
