// The backend race (dtmpc/eval/solution_race.h): every rival solves the
// reference loop's own problems; entries, distances and standings agree with
// what each solve returned. Iterations budget mode: no clock changes an outcome.

#include "dtmpc/eval/solution_race.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/plan_distance.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc {
namespace {

Scenario short_run() {
  return load_scenario(
      "phantom_cleared",
      {"solver.budget_mode=iterations", "solver.time_budget_s=0.4",
       "loop.initial_time_budget_s=0.8", "loop.duration_s=1.2", "horizon.num_steps=24"});
}

std::vector<std::string> available_backends() {
  std::vector<std::string> out;
  for (const BackendInfo& b : solver_backends()) {
    if (b.available) out.push_back(b.name);
  }
  return out;
}

/// Runs the race's loop and races every replan; returns the raced replans.
std::vector<RaceReplan> run_race(SolutionRace& race, RunResult* run_out = nullptr) {
  std::vector<RaceReplan> out;
  RunResult run = run_closed_loop(race.loop_scenario(), {}, [&](const RunResult& r, int i) {
    out.push_back(race.race(r, i));
    return true;
  });
  if (run_out) *run_out = std::move(run);
  return out;
}

TEST(SolutionRace, EveryBackendSolvesTheReferenceLoopsProblems) {
  const Scenario scenario = short_run();
  SolutionRace race(scenario, {});
  const std::vector<std::string> names = available_backends();
  ASSERT_GE(names.size(), 2u) << "the race needs two available backends";
  EXPECT_EQ(race.reference(), names.front());
  EXPECT_EQ(race.backends(), names);  // the registry's order: any new backend joins
  EXPECT_EQ(race.loop_scenario().config.loop.solver, names.front());
  RunResult run;
  const std::vector<RaceReplan> replans = run_race(race, &run);
  ASSERT_EQ(replans.size(), run.steps.size());
  ASSERT_GE(replans.size(), 3u);
  int rival_accepted = 0;
  for (size_t i = 0; i < replans.size(); ++i) {
    const RaceReplan& r = replans[i];
    const PlannerStep& ref = run.steps[i];
    ASSERT_EQ(r.entries.size(), names.size());
    EXPECT_EQ(r.index, static_cast<int>(i));
    EXPECT_EQ(r.entries[0].backend, names[0]);
    EXPECT_EQ(r.entries[0].step.plan.branches.size(), ref.plan.branches.size());
    // t_pin of the unmodified configuration: the first replan's initial budget, then 0.4 s
    EXPECT_DOUBLE_EQ(r.realtime_budget_s, i == 0 ? 0.8 : 0.4);
    for (size_t b = 0; b < r.entries.size(); ++b) {
      const RaceEntry& e = r.entries[b];
      EXPECT_EQ(e.backend, names[b]);
      // the same problem: measured state, pinned inputs and time of the reference replan
      EXPECT_EQ(e.step.x0, ref.x0);
      EXPECT_EQ(e.step.pinned, ref.pinned);
      EXPECT_EQ(e.step.time_s, ref.time_s);
      // the distance of whatever each solve returned (accepted or the rejected candidate)
      EXPECT_DOUBLE_EQ(e.plan_distance_m, plan_position_distance_m(ref.plan, e.step.plan));
      EXPECT_GE(e.plan_distance_m, 0.0);
      if (b == 0) {
        EXPECT_EQ(e.plan_distance_m, 0.0);
      } else if (e.step.solved) {
        ++rival_accepted;
      }
      if (e.met_realtime_budget) {
        EXPECT_TRUE(e.step.solved);
      }
    }
  }
  EXPECT_GT(rival_accepted, 0) << "no rival's plan was accepted in the iterations mode";

  const std::vector<RaceStanding> st = race.standings();
  ASSERT_EQ(st.size(), names.size());
  for (size_t b = 0; b < st.size(); ++b) {
    int accepted = 0, met = 0, common = 0;
    double cost = 0.0, ref_cost = 0.0;
    for (const RaceReplan& r : replans) {
      accepted += r.entries[b].step.solved ? 1 : 0;
      met += r.entries[b].met_realtime_budget ? 1 : 0;
      if (r.entries[b].step.solved && r.entries[0].step.solved) {
        ++common;
        cost += r.entries[b].step.evaluation.total_cost;
        ref_cost += r.entries[0].step.evaluation.total_cost;
      }
    }
    EXPECT_EQ(st[b].backend, names[b]);
    EXPECT_EQ(st[b].replans, static_cast<int>(replans.size()));
    EXPECT_EQ(st[b].accepted, accepted);
    EXPECT_EQ(st[b].met_budget, met);
    EXPECT_EQ(st[b].common_replans, common);
    if (common > 0) {
      EXPECT_NEAR(st[b].total_cost_mean, cost / common, 1e-9 * std::abs(cost / common) + 1e-12);
      EXPECT_NEAR(st[b].reference_total_cost_mean, ref_cost / common,
                  1e-9 * std::abs(ref_cost / common) + 1e-12);
    } else {
      EXPECT_TRUE(std::isnan(st[b].total_cost_mean));
    }
    if (b == 0) {
      EXPECT_EQ(st[b].common_replans, st[b].accepted);
    }
  }
  EXPECT_EQ(st[0].plan_distance_max_m, 0.0);
}

TEST(SolutionRace, ABackendWithoutTimeIsRejectedAndFarFromNothing) {
  const Scenario scenario = short_run();
  const std::vector<std::string> names = available_backends();
  ASSERT_GE(names.size(), 2u);
  RaceOptions o;
  o.rivals = {names[1]};
  o.time_budget_s[names[1]] = 1e-6;  // one iteration: no warm solve converges
  SolutionRace race(scenario, o);
  const std::vector<RaceReplan> replans = run_race(race);
  ASSERT_GE(replans.size(), 3u);
  // the first solve (a cold start) gets loop.initial_time_budget_s whatever the budget
  EXPECT_EQ(replans[0].entries[1].step.iteration_budget, 200);
  for (const RaceReplan& r : replans) {
    ASSERT_EQ(r.entries.size(), 2u);
    if (r.index == 0) continue;
    const RaceEntry& e = r.entries[1];
    EXPECT_FALSE(e.step.solved) << "replan " << r.index << ": " << to_string(e.step.summary.status);
    EXPECT_FALSE(e.met_realtime_budget);
    // its candidate after one iteration is still compared with the reference's plan
    EXPECT_DOUBLE_EQ(e.plan_distance_m,
                     plan_position_distance_m(r.entries[0].step.plan, e.step.plan));
    EXPECT_EQ(e.step.iteration_budget, 1);
  }
  const std::vector<RaceStanding> st = race.standings();
  EXPECT_EQ(st[1].accepted, replans[0].entries[1].step.solved ? 1 : 0);
  EXPECT_EQ(st[1].met_budget, replans[0].entries[1].met_realtime_budget ? 1 : 0);
  EXPECT_LE(st[1].common_replans, st[1].accepted);
  EXPECT_EQ(st[1].replans, static_cast<int>(replans.size()));
  EXPECT_GT(st[0].accepted, 1);

  const nlohmann::json j = race_replan_to_json(replans.back(), race.reference(), 1e-4);
  EXPECT_EQ(j.at("reference"), names[0]);
  EXPECT_FALSE(j.at("entries")[1].at("accepted").get<bool>());
  EXPECT_EQ(j.at("entries")[0].at("plan_distance_m"), 0.0);
  EXPECT_TRUE(j.at("entries")[0].at("verdict").at("cost_by_family").contains("comfort"));
}

TEST(SolutionRace, RefusesWhatItCannotRace) {
  const Scenario scenario = short_run();
  const std::vector<std::string> names = available_backends();
  auto refused = [&](RaceOptions o, const std::string& needle) {
    try {
      SolutionRace race(scenario, std::move(o));
      ADD_FAILURE() << "accepted; expected a refusal naming " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  RaceOptions unknown;
  unknown.rivals = {"no_such_backend"};
  refused(unknown, "no_such_backend");
  RaceOptions twice;
  twice.reference = names[0];
  twice.rivals = {names[0]};
  refused(twice, "listed twice");
  RaceOptions zero;
  zero.time_budget_s[names[0]] = 0.0;
  refused(zero, "positive");
  RaceOptions outsider;
  outsider.rivals = {names[1]};
  outsider.time_budget_s["no_such_backend"] = 1.0;
  refused(outsider, "not in the race");
}

}  // namespace
}  // namespace dtmpc
