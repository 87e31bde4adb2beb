// The backend comparison (dtmpc/eval/compare.h, compare_tables.h, compare_json.h): the growth
// exponents in closed form, "n/a" and null for what does not exist, and a small comparison of
// Ipopt on the phantom scenario in the iterations budget mode.

#include "dtmpc/eval/compare.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/core/percentile.h"
#include "dtmpc/eval/compare_json.h"
#include "dtmpc/eval/compare_tables.h"
#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

InstanceResult instance(const std::string& backend, int N, double wall_s, int iterations,
                        SolveStatus status = SolveStatus::kSuccess) {
  InstanceResult r;
  r.backend = backend;
  r.num_steps = N;
  r.num_variables = 10 * N;
  r.step.summary.status = status;
  r.step.summary.wall_time_s = wall_s;
  r.step.summary.iterations = iterations;
  return r;
}

TEST(Compare, GrowthExponentsOfTimeAndTimePerIteration) {
  // a: t ~ N^2 (10 ms at N = 30, 160 ms at N = 120), per iteration 1 ms -> 8 ms: N^1.5.
  // b: its largest instance is not usable: no time exponent, the per-iteration one remains.
  const std::vector<InstanceResult> instances = {
      instance("a", 30, 0.010, 10),  instance("b", 30, 0.020, 10),
      instance("a", 60, 0.040, 15),  instance("b", 60, 0.050, 10),
      instance("a", 120, 0.160, 20), instance("b", 120, 0.080, 10, SolveStatus::kTimeLimit)};
  const std::vector<GrowthRow> rows = growth_rows(instances, {"a", "b"}, {30, 60, 120});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].backend, "a");
  ASSERT_EQ(rows[0].points.size(), 3u);
  EXPECT_EQ(rows[0].points[2].num_variables, 1200);
  EXPECT_NEAR(rows[0].points[2].time_ms, 160.0, 1e-9);
  EXPECT_NEAR(rows[0].points[2].ms_per_iteration, 8.0, 1e-9);
  EXPECT_NEAR(rows[0].exponent_time, 2.0, 1e-12);
  EXPECT_NEAR(rows[0].exponent_per_iteration, 1.5, 1e-12);
  EXPECT_FALSE(rows[1].points[2].usable);
  EXPECT_EQ(rows[1].points[2].status, "time_limit");
  EXPECT_EQ(rows[1].exponent_time, kInf);
  EXPECT_NEAR(rows[1].exponent_per_iteration, 1.0, 1e-12);  // 2 ms -> 8 ms over N x 4
  EXPECT_TRUE(growth_rows(instances, {"a", "b"}, {60}).empty());
}

TEST(Compare, TablesAndJsonSayWhatDoesNotExist) {
  CompareRequest request;
  request.scenario = load_scenario("phantom_cleared");
  request.horizons = {30, 120};
  request.command_line = "dtmpc compare phantom_cleared";
  CompareResults results;
  results.instances = {instance("a", 30, 0.010, 0, SolveStatus::kNumericalError)};
  results.instances[0].step.evaluation.total_cost = kInf;
  LoopResult loop;
  loop.backend = "a";
  loop.cost_median = kInf;  // no accepted plan
  loop.max_violation = kInf;
  results.loops = {loop};
  const std::string md = compare_tables_markdown(request, results);
  EXPECT_NE(md.find("Single instance (first replan"), std::string::npos);
  EXPECT_NE(md.find("numerical_error"), std::string::npos);
  EXPECT_NE(md.find("n/a"), std::string::npos);  // ms / iteration without iterations, cost
  EXPECT_TRUE(growth_table(request, results).empty());
  EXPECT_NE(loop_table(request, results).find("Closed loop ("), std::string::npos);
  results.loops.clear();
  EXPECT_TRUE(loop_table(request, results).empty());
  results.loops = {loop};

  const nlohmann::json j = compare_to_json(request, results, "build text\n");
  EXPECT_EQ(j.at("build"), "build text\n");
  EXPECT_EQ(j.at("command"), "dtmpc compare phantom_cleared");
  EXPECT_TRUE(j.at("instances")[0].at("evaluation").at("total_cost").is_null());
  EXPECT_TRUE(j.at("closed_loop")[0].at("cost_median").is_null());
  EXPECT_TRUE(j.at("closed_loop")[0].at("max_violation").is_null());
  EXPECT_TRUE(j.at("growth").empty());
}

TEST(Compare, IpoptOnThePhantomScenarioIsSafe) {
  CompareRequest request;
  request.scenario = load_scenario(
      "phantom_cleared",
      {"solver.budget_mode=iterations", "loop.duration_s=1.2", "horizon.num_steps=24"});
  request.backends = {"ipopt"};
  request.horizons = {24};
  request.instance_budget_s = 10.0;
  request.tolerance = request.scenario.config.solver.constraint_tolerance;
  const CompareResults results = run_comparison(request);
  ASSERT_EQ(results.instances.size(), 1u);
  const InstanceResult& first = results.instances[0];
  EXPECT_EQ(first.num_steps, 24);
  EXPECT_GT(first.num_variables, 0);
  EXPECT_TRUE(first.step.summary.usable()) << to_string(first.step.summary.status);
  EXPECT_TRUE(first.step.solved) << first.step.note;
  EXPECT_LE(first.step.evaluation.max_violation_overall(), request.tolerance);
  EXPECT_TRUE(results.growth.empty());  // one horizon

  ASSERT_EQ(results.loops.size(), 1u);
  const LoopResult& loop = results.loops[0];
  EXPECT_EQ(loop.backend, "ipopt");
  EXPECT_GT(loop.accepted, 0);
  EXPECT_EQ(loop.summary.collisions, 0);
  EXPECT_EQ(loop.accepted_over_tolerance, 0);
  EXPECT_TRUE(loop.safe);
  EXPECT_TRUE(std::isfinite(loop.cost_median));
  EXPECT_LE(loop.max_violation, request.tolerance);
}

}  // namespace
}  // namespace dtmpc
