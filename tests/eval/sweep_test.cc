// The seed sweep (dtmpc/eval/sweep.h): the seed list, the failure counts of a run (each replan
// counted once under its reason), the table and a two-seed sweep in the iterations budget mode.

#include "dtmpc/eval/sweep.h"

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/planner/braking_reference.h"
#include "dtmpc/route/mpcc.h"
#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

TEST(Sweep, ParsesSeedsAndRanges) {
  EXPECT_EQ(parse_seed_list("1-3,7"), (std::vector<int>{1, 2, 3, 7}));
  EXPECT_EQ(parse_seed_list("3,5,11-13"), (std::vector<int>{3, 5, 11, 12, 13}));
  EXPECT_EQ(parse_seed_list("0"), std::vector<int>{0});
  EXPECT_EQ(parse_seed_list("4-4,4"), (std::vector<int>{4, 4}));
  EXPECT_EQ(parse_seed_list("0-10000").size(), 10001u);
  for (const char* bad : {"", "a", "5-2", "-1", "0-10001", "1,,x", "2-b"}) {
    EXPECT_THROW(parse_seed_list(bad), std::invalid_argument) << bad;
  }
  try {
    parse_seed_list("5-2");
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "expected a list of seeds and ranges like 1-20,31, got \"5-2\"");
  }
}

/// A replan that was not accepted, at measured speed `v`.
PlannerStep rejected(SolveStatus status, double v, int nx, bool late = false) {
  PlannerStep s;
  s.summary.status = status;
  s.x0.assign(nx, 0.0);
  s.x0[StateIndex::kV] = v;
  s.deadline_missed = late;
  s.solved = false;
  return s;
}

TEST(Sweep, CountsEachRejectedReplanUnderItsReason) {
  const Scenario scenario = load_scenario("phantom_cleared");
  RunResult run;
  run.config = scenario.config;
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  const double slow = 0.5 * kNearStandstillMps, moving = 5.0;
  run.steps = {rejected(SolveStatus::kInfeasible, slow, nx),
               rejected(SolveStatus::kInfeasible, moving, nx),
               rejected(SolveStatus::kTimeLimit, moving, nx),
               rejected(SolveStatus::kSuccess, moving, nx, /*late=*/true),
               rejected(SolveStatus::kMaxIterations, moving, nx),
               rejected(SolveStatus::kNumericalError, slow, nx)};
  run.summary.replans = 6;
  run.summary.collisions = 1;
  const SweepCounts c = count_sweep_run(run, scenario);
  EXPECT_EQ(c.runs, 1);
  EXPECT_EQ(c.replans, 6);
  EXPECT_EQ(c.collisions, 1);
  EXPECT_EQ(c.infeasible, 2);
  EXPECT_EQ(c.infeasible_near_standstill, 1);
  EXPECT_EQ(c.time_limit, 1);
  EXPECT_EQ(c.late, 1);
  EXPECT_EQ(c.deadline_misses(), 2);
  EXPECT_EQ(c.other_failures, 2);
  EXPECT_EQ(c.moving_replans, 0);  // none was accepted
  EXPECT_EQ(c.moving_excess_m, 0.0);

  SweepCounts sum = c;
  sum.crc_max = 0.02;
  const SweepCounts more{.runs = 1,
                         .infeasible = 3,
                         .moving_excess_m = 0.25,
                         .continued = 2,
                         .z_plan_ticks = 4,
                         .full_braking_ticks = 1,
                         .crc_violating = 1,
                         .crc_max = 0.05};
  sum.add(more);
  EXPECT_EQ(sum.runs, 2);
  EXPECT_EQ(sum.infeasible, 5);
  EXPECT_EQ(sum.moving_excess_m, 0.25);  // the larger, not the sum
  EXPECT_EQ(sum.continued, c.continued + 2);
  EXPECT_EQ(sum.z_plan_ticks, c.z_plan_ticks + 4);
  EXPECT_EQ(sum.full_braking_ticks, c.full_braking_ticks + 1);
  EXPECT_EQ(sum.crc_violating, c.crc_violating + 1);
  EXPECT_EQ(sum.crc_max, 0.05);  // the larger, not the sum
  EXPECT_EQ(sweep_counts_json(sum).at("crc_max_violation"), 0.05);
  EXPECT_EQ(sweep_counts_json(sum).at("deadline_misses"), 2);
}

TEST(Sweep, TablesOneRowPerScenarioAndTheTotal) {
  const SweepCounts a{.runs = 2, .replans = 40, .infeasible = 1};
  const SweepCounts b{.runs = 2, .replans = 30, .moving_excess_m = 0.25};
  SweepCounts total = a;
  total.add(b);
  const std::string md = sweep_table_markdown({"phantom_cleared", "two_groups"}, {a, b}, total);
  std::istringstream lines(md);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] == '|') rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 5u) << md;  // header, rule, two scenarios, all
  EXPECT_EQ(rows[2].rfind("| phantom_cleared ", 0), 0u);
  EXPECT_EQ(rows[4].rfind("| all ", 0), 0u);
  EXPECT_NE(rows[4].find("|    4 |      70 |          1 |"), std::string::npos) << rows[4];
  EXPECT_NE(rows[4].find("|     0.250 |"), std::string::npos) << rows[4];  // excess [m]
  EXPECT_NE(md.find("\ninfeasible v<1: of them"), std::string::npos);
  EXPECT_THROW(sweep_table_markdown({"a"}, {a, b}, total), std::invalid_argument);
}

TEST(Sweep, RunsEverySeedOfEveryScenario) {
  const std::vector<std::string> overrides = {"solver.budget_mode=iterations",
                                              "loop.duration_s=1.2", "horizon.num_steps=24"};
  std::vector<int> seen;
  const SweepResult r = run_sweep(
      {"phantom_cleared"}, {1, 2}, overrides,
      [&](int done, int total, const std::string& scenario, int seed, const SweepCounts& c) {
        seen.push_back(seed);
        EXPECT_EQ(done, static_cast<int>(seen.size()));
        EXPECT_EQ(total, 2);
        EXPECT_EQ(scenario, "phantom_cleared");
        EXPECT_GT(c.replans, 0);
      });
  EXPECT_EQ(seen, (std::vector<int>{1, 2}));
  ASSERT_EQ(r.per_scenario.size(), 1u);
  EXPECT_EQ(r.total.runs, 2);
  EXPECT_EQ(r.total.replans, r.json.at("runs")[0].at("replans").get<int>() +
                                 r.json.at("runs")[1].at("replans").get<int>());
  EXPECT_EQ(r.total.collisions, 0);
  EXPECT_GT(r.total.moving_replans, 0);
  // The accepted plans of the moving vehicle meet the contouring bounds on the hard rows (up to
  // the solver's constraint tolerance).
  EXPECT_LE(r.total.moving_excess_m, 1e-3);
  EXPECT_EQ(r.json.at("runs")[1].at("seed"), 2);
  EXPECT_EQ(r.json.at("totals").at("all").at("runs"), 2);
  EXPECT_EQ(r.json.at("overrides"), overrides);
  EXPECT_THROW(run_sweep({"no_such_scenario"}, {1}, overrides), std::exception);
}

}  // namespace
}  // namespace dtmpc
