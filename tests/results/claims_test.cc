// The paper's qualitative claims that docs/results.md reports as passing
// (results/claims.h), rerun under the report's overrides in the iterations
// budget mode, so each verdict is the same on any machine and under any
// load. A row that fails in the report is not asserted here: it is diagnosed
// in docs/paper-fidelity.md.

#include "dtmpc/results/claims.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {
namespace {

// The report's default --time-budget [s].
constexpr double kReportBudget = 5.0;

Scenario scenario(const std::string& name, const std::string& planner,
                  std::vector<std::string> extra = {}) {
  std::vector<std::string> o = claim_run_overrides(kReportBudget);
  o.insert(o.begin(), "loop.planner=" + planner);
  o.insert(o.end(), extra.begin(), extra.end());
  return load_scenario(name, o);
}

RunResult run(const std::string& name, const std::string& planner,
              std::vector<std::string> extra = {}) {
  return run_closed_loop(scenario(name, planner, std::move(extra)));
}

double merge(const Scenario& sc, IntersectionSpec::Kind kind) {
  for (const IntersectionSpec& x : sc.intersections) {
    if (x.kind == kind) return x.ego_merge_s_m;
  }
  ADD_FAILURE() << sc.name << " has no intersection of the kind";
  return 0.0;
}

TEST(ClaimOverrides, CountTheBudgetInIterations) {
  const Scenario sc = scenario("phantom_cleared", "dt");
  EXPECT_TRUE(sc.config.solver.deterministic());
  EXPECT_DOUBLE_EQ(sc.config.solver.time_budget_s, kReportBudget);
}

TEST(Claims, PhantomClearedMoreComfortableAndEquallySafe) {
  const RunResult dt = run("phantom_cleared", "dt");
  const RunResult cv = run("phantom_cleared", "conventional");
  const ClaimCheck comfort = phantom_comfort_claim(dt, cv, "Fig. 7a");
  EXPECT_TRUE(comfort.passed) << comfort.measured;
  const ClaimCheck safety = phantom_safety_claim(dt, cv, "Fig. 7a");
  EXPECT_TRUE(safety.passed) << safety.measured;
}

TEST(Claims, PhantomPersistentEquallySafe) {
  const RunResult dt = run("phantom_persistent", "dt");
  const RunResult cv = run("phantom_persistent", "conventional");
  const ClaimCheck safety = phantom_safety_claim(dt, cv, "Fig. 7b");
  EXPECT_TRUE(safety.passed) << safety.measured;
}

TEST(Claims, TwoObstacleGroupsSShape) {
  const RunResult dt = run("s_shape_two_groups", "dt");
  const ClaimCheck postponed = postponed_decision_claim(dt, "Fig. 10");
  EXPECT_TRUE(postponed.passed) << postponed.measured;
  const ClaimCheck safety = obstacle_safety_claim(dt, "Fig. 10");
  EXPECT_TRUE(safety.passed) << safety.measured;
}

TEST(Claims, TwoObstacleGroupsCorner) {
  const RunResult dt = run("corner_180_two_groups", "dt");
  const ClaimCheck postponed = postponed_decision_claim(dt, "Fig. 11");
  EXPECT_TRUE(postponed.passed) << postponed.measured;
  const ClaimCheck safety = obstacle_safety_claim(dt, "Fig. 11");
  EXPECT_TRUE(safety.passed) << safety.measured;
}

TEST(Claims, TwoObstacleGroupsLessSpeedLossThanConventional) {
  for (const char* name : {"s_shape_two_groups", "corner_180_two_groups"}) {
    const RunResult dt = run(name, "dt");
    const RunResult cv = run(name, "conventional");
    const ClaimCheck loss = obstacle_speed_loss_claim(dt, cv, "Fig. 10/11");
    EXPECT_TRUE(loss.passed) << name << ": " << loss.measured;
  }
}

TEST(Claims, LimitedFieldOfViewLongerRangeEarlierAndGentler) {
  const std::vector<double> ranges = {20.0, 30.0, 50.0, 70.0};
  std::vector<RunResult> runs;
  double merge_s = 0.0;
  for (double r : ranges) {
    const Scenario sc = scenario("limited_fov_intersection", "dt",
                                 {"sensor.range_m=" + std::to_string(static_cast<int>(r))});
    merge_s = merge(sc, IntersectionSpec::Kind::kYield);
    runs.push_back(run_closed_loop(sc));
  }
  std::vector<const RunResult*> ptrs;
  for (const RunResult& r : runs) ptrs.push_back(&r);
  const ClaimCheck fov = fov_claim(ptrs, ranges, merge_s);
  EXPECT_TRUE(fov.passed) << fov.measured;
}

TEST(Claims, RightOfWayProceedsWhileKeepingAYieldOption) {
  const Scenario sc = scenario("t_intersection_rule_violation", "dt");
  const RunResult dt = run_closed_loop(sc);
  const ClaimCheck proceeds =
      right_of_way_proceeds_claim(dt, merge(sc, IntersectionSpec::Kind::kRightOfWay));
  EXPECT_TRUE(proceeds.passed) << proceeds.measured;
}

// The checks themselves: a claim that the numbers contradict fails.
TEST(ClaimChecks, FailWhenTheNumbersContradictTheClaim) {
  RunResult dt, cv;
  dt.scenario = cv.scenario = "synthetic";
  dt.summary.max_decel_mps2 = 3.0;
  cv.summary.max_decel_mps2 = 2.0;
  dt.summary.min_speed_mps = cv.summary.min_speed_mps = 5.0;
  EXPECT_FALSE(phantom_comfort_claim(dt, cv, "Fig. 7a").passed);
  EXPECT_TRUE(phantom_comfort_claim(
                  cv,
                  [&] {
                    RunResult worse = dt;
                    worse.summary.min_speed_mps = 4.0;
                    return worse;
                  }(),
                  "Fig. 7a")
                  .passed);
  dt.summary.collisions = 1;
  EXPECT_FALSE(phantom_safety_claim(dt, cv, "Fig. 7a").passed);
  dt.summary.collisions = 0;
  dt.summary.min_chance_margin_m = -0.5;
  EXPECT_FALSE(phantom_safety_claim(dt, cv, "Fig. 7a").passed);
  EXPECT_FALSE(postponed_decision_claim(RunResult{}, "Fig. 10").passed);

  BenchRow kin, dyn;
  kin.bench.label = dyn.bench.label = "table2";
  kin.bench.scenario = dyn.bench.scenario = "s_shape_free";
  kin.bench.model = "kinematic";
  dyn.bench.model = "dynamic";
  kin.avg_ms = 10.0;
  dyn.avg_ms = 21.0;
  EXPECT_TRUE(table2_claim({kin, dyn}).passed);
  dyn.avg_ms = 10.5;
  EXPECT_FALSE(table2_claim({kin, dyn}).passed);
  EXPECT_FALSE(table2_claim({}).passed);
}

}  // namespace
}  // namespace dtmpc
