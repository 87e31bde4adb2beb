// The episode audit against hand-made runs with known answers (contact
// attribution, stop checks in closed form) and against a real closed-loop
// run (the replayed world reproduces the loop's own collision flags and gaps).

#include "dtmpc/campaign/audit.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {
namespace {

using nlohmann::json;

json agent(const std::string& id, double s, double speed, bool real,
           std::optional<double> resolved = std::nullopt) {
  json a = {{"id", id}, {"route", "road"}, {"s_m", s}, {"speed_mps", speed}, {"real", real}};
  if (speed == 0.0) a["behavior"] = {{"type", "static"}};
  if (!real) a["existence_probability"] = 0.5;
  if (resolved) a["resolved_at_s"] = *resolved;
  return a;
}

/// A straight road; the ego at s = 10 m.
Scenario road_scenario() {
  const json doc = {
      {"name", "audit_road"},
      {"duration_s", 4.0},
      {"routes",
       {{{"id", "road"},
         {"speed_limit_mps", 13.0},
         {"lane_half_width_m", 1.75},
         {"start", {{"x_m", 0.0}, {"y_m", 0.0}, {"heading_deg", 0.0}}},
         {"segments", {{{"straight_m", 300.0}}}}}}},
      {"ego", {{"route", "road"}, {"s_m", 10.0}, {"speed_mps", 5.0}}},
      {"agents",
       {agent("wall", 30.0, 0.0, true), agent("tailgater", 0.0, 8.0, true),
        agent("ghost_resolved", 22.0, 0.0, false, 1.0), agent("ghost", 16.5, 0.0, false, 50.0)}}};
  const std::string defaults_file = std::string(DTMPC_TEST_SOURCE_DIR) + "/scenarios/defaults.json";
  return scenario_from_json(doc, read_json_file(defaults_file), "audit_road.json", defaults_file);
}

/// Ticks of an ego driving along the road at 5 m/s from s = 10 until s = 26,
/// then standing.
RunResult road_run(const Scenario& sc) {
  RunResult run;
  run.scenario = sc.name;
  run.config = sc.config;
  const double dt = sc.config.ocp.sample_time_s;
  for (int t = 0; t < 40; ++t) {
    Tick tk;
    tk.time_s = (t + 1) * dt;
    const double s = std::min(10.0 + 5.0 * tk.time_s, 26.0);
    tk.s_m = s;
    tk.ego = {s, 0.0, 0.0, s < 26.0 ? 5.0 : 0.0};
    tk.accel_mps2 = s < 26.0 ? 0.0 : -5.0;
    tk.min_gap_m = std::nan("");  // not compared here (the replay check has its own test)
    run.ticks.push_back(tk);
  }
  return run;
}

TEST(EpisodeAudit, AttributesContactsToRealOrPhantomAndToFault) {
  const Scenario sc = road_scenario();
  const EpisodeAudit a = audit_run(sc, road_run(sc));
  ASSERT_EQ(a.contacts.size(), 3u);
  // The phantom the perception still reports, driven into at once (ego at fault).
  EXPECT_EQ(a.contacts[0].agent, "ghost");
  EXPECT_FALSE(a.contacts[0].real);
  EXPECT_TRUE(a.contacts[0].ego_at_fault);
  // The tailgater runs into the moving ego from behind: not the ego's fault.
  EXPECT_EQ(a.contacts[1].agent, "tailgater");
  EXPECT_TRUE(a.contacts[1].real);
  EXPECT_FALSE(a.contacts[1].ego_at_fault);
  // The ego drives into the standing wall.
  EXPECT_EQ(a.contacts[2].agent, "wall");
  EXPECT_TRUE(a.contacts[2].real);
  EXPECT_TRUE(a.contacts[2].ego_at_fault);
  EXPECT_NEAR(a.contacts[2].ego_speed_mps, 5.0, 1e-12);
  // ghost_resolved is passed after the perception dropped it: no contact.
  // Comfort: one step from 0 to -5 m/s^2.
  EXPECT_DOUBLE_EQ(a.max_decel_mps2, 5.0);
  EXPECT_NEAR(a.max_abs_jerk_mps3, 5.0 / sc.config.ocp.sample_time_s, 1e-9);
}

TEST(EpisodeAudit, StopChecksAreTheZPlanAtTheTruthInClosedForm) {
  const Scenario sc = road_scenario();
  RunResult run = road_run(sc);
  const OcpOptions& o = sc.config.ocp;
  const int k = o.pinned_steps;
  const double dt = o.sample_time_s;
  // Replan at tick 0: measured s 0.3 m ahead of the truth (10 m); the planner
  // saw 20 m of free road ahead of its measured position.
  PlannerStep step;
  step.solved = true;
  step.time_s = 0.0;
  step.x0 = {10.3, 0.0, 0.0, 5.0, 10.3};
  step.scene.visible_until_s = 30.3;
  step.scene.yield_stop_s = 14.0;
  ObjectPrediction wall;
  wall.id = "wall";
  wall.length_m = 4.5;
  ObjectPrediction::Sample now;
  now.s_m = 30.4;  // measured
  now.follow = true;
  wall.samples = {now};
  step.scene.objects = {wall};
  step.evaluation.z_plan_margin_m = 1.0;
  run.steps.push_back(step);
  // A rejected replan is not checked.
  PlannerStep rejected = step;
  rejected.solved = false;
  rejected.time_s = k * dt;
  run.steps.push_back(rejected);

  const EpisodeAudit a = audit_run(sc, run);
  const Tick& at_2k = run.ticks[2 * k - 1];
  const double stop = stop_position(at_2k.s_m + 0.5 * o.vehicle.length_m, at_2k.ego[3], o.ego_stop);
  const double gap = o.standstill_gap_m;
  auto kind = [&](const std::string& name) {
    for (const auto& [n, c] : a.stop_checks) {
      if (n == name) return c;
    }
    ADD_FAILURE() << name;
    return StopCheckCount{};
  };
  // Visibility: the limit moves with the truth, 10 + 20 = 30 m.
  EXPECT_EQ(kind("visibility").checks, 1);
  EXPECT_EQ(kind("visibility").violations, stop + gap > 30.0 ? 1 : 0);
  EXPECT_NEAR(kind("visibility").worst_excess_m, stop + gap - 30.0, 1e-9);
  // Yield at 14 m: the Z-plan from 5 m/s cannot stop there.
  EXPECT_EQ(kind("yield").checks, 1);
  EXPECT_EQ(kind("yield").violations, 1);
  EXPECT_NEAR(kind("yield").worst_excess_m, stop + gap - 14.0, 1e-9);
  // Follow the standing wall: its true rear is 30 - 2.25 m (not the measured 30.4).
  EXPECT_EQ(kind("follow").checks, 1);
  EXPECT_NEAR(kind("follow").worst_excess_m, stop - 27.75 + gap, 1e-6);
  EXPECT_EQ(a.total_checks(), 3);
  EXPECT_EQ(a.total_violations(), 1);
  EXPECT_EQ(a.replans, 2);
  EXPECT_EQ(a.solver_failures, 1);

  // The record round-trips.
  const EpisodeAudit b = audit_from_json(audit_to_json(a), "test");
  EXPECT_EQ(b.total_checks(), 3);
  EXPECT_EQ(b.contacts.size(), a.contacts.size());
  EXPECT_DOUBLE_EQ(b.stop_checks[1].second.worst_excess_m, a.stop_checks[1].second.worst_excess_m);
  EXPECT_THROW(audit_from_json(json::object(), "broken.json"), std::runtime_error);
}

TEST(EpisodeAudit, ReplayReproducesTheClosedLoopWorld) {
  // The iterations budget (the campaign default): no clock changes the run, also not an
  // instrumented build's slower solves (under ASan the first wall-clock solve hit its 2 s).
  const Scenario sc = load_scenario(
      "phantom_cleared",
      {"loop.duration_s=2.0", "solver.time_budget_s=2.0", "solver.budget_mode=iterations"});
  const RunResult run = run_closed_loop(sc);
  const EpisodeAudit a = audit_run(sc, run);
  EXPECT_EQ(a.replay_gap_mismatch_m, 0.0);
  EXPECT_EQ(a.ticks, static_cast<int>(run.ticks.size()));
  EXPECT_EQ(a.fallback_ticks, run.summary.fallback_steps);
  // The audit's solver failures are the replans not accepted for any reason, late ones included
  // (the run summary counts deadline misses apart).
  int not_accepted = 0;
  for (const PlannerStep& s : run.steps) not_accepted += s.solved ? 0 : 1;
  EXPECT_EQ(a.solver_failures, not_accepted);
  int real = 0;
  for (const ContactEvent& c : a.contacts) real += c.real ? 1 : 0;
  EXPECT_EQ(real, run.summary.collisions);
  // The unresolved phantom ahead in the lane is followed: checked every accepted replan.
  int follow_phantom = 0;
  for (const auto& [n, c] : a.stop_checks) {
    if (n == "follow_phantom") follow_phantom = c.checks;
  }
  EXPECT_GT(follow_phantom, 0);
}

}  // namespace
}  // namespace dtmpc
