// Edits applied from the current instant (sim/scenario_edit.h, sim/closed_loop_run.h): the loop
// continues from the ego's state and time with the edited world; the warm start and the pinned
// inputs stay exactly when replan_continuity() says; a run with edits replays from its log.
//
// The scenario: s_shape_free (no obstacle) with a static 1 m box parked beyond the sensor's
// range; the edit moves it 15 m in front of the ego, 0.8 m left of the centreline (passed
// laterally, as the obstacles of s_shape_two_groups). Iterations budget: no clock decides.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop_run.h"
#include "dtmpc/sim/replay.h"
#include "dtmpc/sim/world.h"

namespace dtmpc {
namespace {

using json = nlohmann::json;

constexpr int kEditBefore = 5;  // the edit applies before replan 5 (t = 1.0 s: k = 2, t_s = 0.1)

std::shared_ptr<const Scenario> box_scenario(std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), {"solver.budget_mode=iterations", "solver.time_budget_s=2.0",
                                       "loop.duration_s=4"});
  Scenario s = load_scenario("s_shape_free", overrides);
  AgentSpec box;
  box.id = "box";
  box.route = "s_road";
  box.s_m = 150.0;
  box.d_m = 0.8;
  box.length_m = 1.0;
  box.width_m = 1.0;
  box.behavior.kind = AgentBehavior::Kind::kStatic;
  s.agents.push_back(box);
  return std::make_shared<const Scenario>(std::move(s));
}

/// Runs `scenario` to the end, applying `edit(loop)` before replan `before` when given.
RunResult run_with(const std::shared_ptr<const Scenario>& scenario, int before,
                   const std::function<json(ClosedLoopRun&)>& patch = {}) {
  ClosedLoopRun loop(scenario);
  while (!loop.done()) {
    if (patch && loop.replans() == before) {
      loop.apply(prepare_edit(loop.scenario(), loop.document(), patch(loop)));
    }
    loop.replan();
  }
  return loop.result();
}

json move_box_ahead(ClosedLoopRun& loop, double ahead_m) {
  const double ego_s = loop.run().ticks.back().s_m;
  return json::array({{{"op", "replace"}, {"path", "/agents/0/s_m"}, {"value", ego_s + ahead_m}}});
}

/// Largest distance between the preferred branches' planned positions of two plans.
double plan_distance(const Plan& a, const Plan& b) {
  const BranchTrajectory& pa = a.branches[a.preferred_branch()];
  const BranchTrajectory& pb = b.branches[b.preferred_branch()];
  double d = 0.0;
  for (int i = 0; i <= std::min(a.layout.num_steps, b.layout.num_steps); ++i) {
    d = std::max(d, std::hypot(pa.state(i)[0] - pb.state(i)[0], pa.state(i)[1] - pb.state(i)[1]));
  }
  return d;
}

/// Largest lateral offset |e| of a plan's preferred branch from the route.
double max_lateral_offset(const Plan& p, const Route& route) {
  const BranchTrajectory& b = p.branches[p.preferred_branch()];
  double d = 0.0, hint = b.state(0)[b.nx - 1];
  for (int i = 0; i <= p.layout.num_steps; ++i) {
    const FrenetPoint f = route.cartesian_to_frenet(b.state(i)[0], b.state(i)[1], hint, 10.0);
    hint = f.s;
    d = std::max(d, std::abs(f.d));
  }
  return d;
}

TEST(MidRunEdit, AnObstacleMovedInFrontOfTheEgoIsAvoidedByTheNextReplan) {
  const auto scenario = box_scenario();
  const RunResult base = run_with(scenario, -1);
  const RunResult edited =
      run_with(scenario, kEditBefore, [](ClosedLoopRun& l) { return move_box_ahead(l, 15.0); });
  ASSERT_EQ(edited.edits.size(), 1u);
  const AppliedEdit& e = edited.edits[0];
  EXPECT_EQ(e.before_replan, kEditBefore);
  EXPECT_NEAR(e.time_s, 1.0, 1e-9);
  // Until the edit the two runs are the same run; the edit does not restart it.
  const int ticks_before = edited.contexts[kEditBefore].first_tick;
  ASSERT_GT(ticks_before, 0);
  for (int i = 0; i < ticks_before; ++i) {
    ASSERT_EQ(edited.ticks[i].ego, base.ticks[i].ego) << "tick " << i;
  }
  // Time continues: the next replan is at the edit's instant, from the ego's state then.
  const PlannerStep& next = edited.steps[kEditBefore];
  EXPECT_NEAR(next.time_s, 1.0, 1e-9);
  EXPECT_EQ(edited.contexts[kEditBefore].ego, edited.ticks[ticks_before - 1].ego);
  // The box is where the edit put it, in view, and the next plan goes around it.
  const ReplanContext& c = edited.contexts[kEditBefore];
  const auto box = std::find_if(c.agents.begin(), c.agents.end(),
                                [](const AgentSnapshot& a) { return a.id == "box"; });
  ASSERT_NE(box, c.agents.end());
  EXPECT_NEAR(box->s_m - c.ego_s_m, 15.0, 0.5);
  ASSERT_EQ(c.perception.objects.size(), 1u);
  ASSERT_TRUE(next.solved) << next.note;
  EXPECT_TRUE(e.continuity.warm_start_kept);
  const Route& route = *scenario->route("s_road").route;
  const double deviation = plan_distance(next.plan, base.steps[kEditBefore].plan);
  EXPECT_GT(deviation, 1.0) << "the plan after the edit hardly differs from the unedited one";
  EXPECT_GT(max_lateral_offset(next.plan, route),
            max_lateral_offset(base.steps[kEditBefore].plan, route) + 0.5)
      << "the plan does not swerve around the box";
  // ... and the run stays clear of it.
  EXPECT_EQ(edited.summary.collisions, 0);
  EXPECT_GT(edited.summary.min_true_gap_m, 0.0);
  EXPECT_EQ(base.summary.collisions, 0);
}

TEST(MidRunEdit, AMovedObjectIsPlannedWhereItIsNotSmoothedFromWhereItWas) {
  // The box in view from the start (60 m ahead), then moved 10 m: the planner's filter of it
  // restarts, so the next replan predicts it from its measured position, as a new detection;
  // smoothed from where it was (gain 0.3), it would lag by about 7 m.
  const auto scenario = box_scenario();
  ClosedLoopRun loop(scenario);
  loop.apply(
      prepare_edit(loop.scenario(), loop.document(),
                   json::parse(R"([{"op": "replace", "path": "/agents/0/s_m", "value": 65}])")));
  for (int i = 0; i < 4; ++i) loop.replan();
  ASSERT_EQ(loop.run().contexts.back().perception.objects.size(), 1u);
  loop.apply(
      prepare_edit(loop.scenario(), loop.document(),
                   json::parse(R"([{"op": "replace", "path": "/agents/0/s_m", "value": 75}])")));
  const PlannerStep& step = loop.replan();
  const PerceivedObject& measured = loop.run().contexts.back().perception.objects.at(0);
  ASSERT_EQ(step.scene.objects.size(), 1u);
  const ObjectPrediction::Sample& planned = step.scene.objects[0].samples.at(0);
  EXPECT_DOUBLE_EQ(planned.x_m, measured.x_m);
  EXPECT_DOUBLE_EQ(planned.y_m, measured.y_m);
}

TEST(MidRunEdit, ContinuityFollowsTheChangedKeys) {
  const RunConfig base = box_scenario()->config;
  auto with = [&](auto change) {
    RunConfig c = base;
    change(c);
    return replan_continuity(base, c);
  };
  const ReplanContinuity same = with([](RunConfig&) {});
  EXPECT_TRUE(same.warm_start_kept && same.multipliers_kept && same.pinned_inputs_kept);
  const ReplanContinuity costs = with([](RunConfig& c) {
    c.ocp.collision_weight *= 2;
    c.ocp.risk_alpha = 0.1;
    c.sensor.range_m = 30;
    c.solver.time_budget_s = 0.1;
  });
  EXPECT_TRUE(costs.warm_start_kept && costs.multipliers_kept && costs.pinned_inputs_kept);
  const ReplanContinuity n = with([](RunConfig& c) { c.ocp.num_steps = 40; });
  EXPECT_FALSE(n.warm_start_kept);
  EXPECT_FALSE(n.multipliers_kept);
  EXPECT_TRUE(n.pinned_inputs_kept);
  EXPECT_NE(n.warm_start_reason.find("horizon.num_steps 60 -> 40"), std::string::npos)
      << n.warm_start_reason;
  const ReplanContinuity k = with([](RunConfig& c) { c.ocp.pinned_steps = 3; });
  EXPECT_FALSE(k.warm_start_kept);
  EXPECT_FALSE(k.pinned_inputs_kept);
  EXPECT_NE(k.pinned_inputs_reason.find("horizon.pinned_steps 2 -> 3"), std::string::npos);
  const ReplanContinuity ts = with([](RunConfig& c) { c.ocp.sample_time_s = 0.05; });
  EXPECT_FALSE(ts.warm_start_kept);
  EXPECT_FALSE(ts.pinned_inputs_kept);
  const ReplanContinuity model =
      with([](RunConfig& c) { c.loop.planner_model = VehicleModelKind::kDynamic; });
  EXPECT_FALSE(model.warm_start_kept);
  EXPECT_TRUE(model.pinned_inputs_kept);
  const ReplanContinuity vehicle = with([](RunConfig& c) { c.ocp.vehicle.mass_kg = 2000; });
  EXPECT_FALSE(vehicle.warm_start_kept);
  EXPECT_NE(vehicle.warm_start_reason.find("vehicle.mass_kg"), std::string::npos);
  const ReplanContinuity backend = with([](RunConfig& c) { c.loop.solver = "slsqp"; });
  EXPECT_TRUE(backend.warm_start_kept);
  EXPECT_FALSE(backend.multipliers_kept);
  EXPECT_TRUE(backend.pinned_inputs_kept);
}

TEST(MidRunEdit, TheWarmStartIsKeptOrDroppedAsSpecified) {
  // A regular budget of 100 iterations against the first solve's 200: a cold start after an
  // edit gets the first solve's.
  const auto scenario = box_scenario({"solver.time_budget_s=0.4"});
  ClosedLoopRun loop(scenario);
  for (int i = 0; i < 3; ++i) loop.replan();
  ASSERT_TRUE(loop.planner().has_warm_start());
  EXPECT_EQ(loop.run().steps.back().iteration_budget, 100);
  // A cost edit keeps the warm start: the next solve has the regular budget.
  loop.apply(
      prepare_edit(loop.scenario(), loop.document(),
                   json::parse(R"([{"op": "replace", "path": "/config/costs/collision/weight",
                                          "value": 150}])")));
  EXPECT_TRUE(loop.planner().has_warm_start());
  loop.replan();
  EXPECT_EQ(loop.run().steps.back().iteration_budget, 100);
  // N changes: the previous plan has another layout; the next solve is cold, with the budget of
  // the first, and plans over the new horizon.
  loop.apply(prepare_edit(loop.scenario(), loop.document(),
                          json::parse(R"([{"op": "replace", "path": "/config/horizon/num_steps",
                                          "value": 40}])")));
  EXPECT_FALSE(loop.run().edits.back().continuity.warm_start_kept);
  EXPECT_TRUE(loop.run().edits.back().continuity.pinned_inputs_kept);
  EXPECT_FALSE(loop.planner().has_warm_start());
  const double t_before = loop.time_s();
  const PlannerStep& cold = loop.replan();
  EXPECT_EQ(cold.time_budget_s, scenario->config.loop.initial_time_budget_s);
  EXPECT_EQ(cold.iteration_budget,
            int(scenario->config.loop.initial_time_budget_s * iterations_per_s(scenario->config)));
  EXPECT_NEAR(cold.time_s, t_before, 1e-12);
  ASSERT_TRUE(cold.solved) << cold.note;
  EXPECT_EQ(cold.plan.layout.num_steps, 40);
  EXPECT_TRUE(loop.planner().has_warm_start());
  EXPECT_EQ(loop.replan().iteration_budget, 100);
  // k changes: the committed inputs are replaced by k steady inputs (a = 0) holding the speed.
  loop.apply(prepare_edit(loop.scenario(), loop.document(),
                          json::parse(R"([{"op": "replace", "path": "/config/horizon/pinned_steps",
                                          "value": 3}])")));
  EXPECT_FALSE(loop.run().edits.back().continuity.pinned_inputs_kept);
  const PlannerStep& held = loop.replan();
  ASSERT_EQ(held.pinned.size(), 9u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(held.pinned[3 * i + 1], 0.0) << "pinned input " << i;
  EXPECT_EQ(loop.run().contexts.back().num_ticks, 3);
  // A model change converts the simulated ego (kinematic -> dynamic: 6 states) and goes on.
  loop.apply(prepare_edit(loop.scenario(), loop.document(),
                          json::parse(R"([{"op": "replace", "path": "/config/loop/planner_model",
                                          "value": "dynamic"}])")));
  const PlannerStep& dyn = loop.replan();
  EXPECT_EQ(dyn.x0.size(), 7u);
  EXPECT_EQ(loop.run().ticks.back().ego.size(), 6u);
  EXPECT_TRUE(dyn.solved) << dyn.note;
}

TEST(MidRunEdit, AgentsContinueFieldByField) {
  Scenario s = *box_scenario();
  AgentSpec car;
  car.id = "car";
  car.route = "s_road";
  car.s_m = 20.0;
  car.speed_mps = 5.0;
  s.agents.push_back(car);
  World w(s);
  for (int i = 0; i < 10; ++i) w.step(0.1, 0.0);
  ASSERT_NEAR(w.agent(1).s_m, 25.0, 1e-9);
  // Moved by +3 m (s_m 20 -> 23): 3 m ahead of where it was, same speed; the box removed.
  Scenario moved = s;
  moved.agents.erase(moved.agents.begin());
  moved.agents[0].s_m = 23.0;
  std::vector<std::string> ids;
  World w2(moved, w, &ids);
  ASSERT_EQ(w2.num_agents(), 1);
  EXPECT_NEAR(w2.agent(0).s_m, 28.0, 1e-9);
  EXPECT_EQ(w2.agent(0).speed_mps, 5.0);
  EXPECT_EQ(ids, std::vector<std::string>{"car"});
  EXPECT_NEAR(w2.time_s(), 1.0, 1e-12);
  // Undoing the move puts it back where it would have been; a speed edit changes the speed only;
  // a new agent appears at its s_m; an existence edit moves nothing.
  Scenario faster = s;
  faster.agents[1].speed_mps = 8.0;
  faster.agents[0].existence_probability = 0.4;
  AgentSpec added = car;
  added.id = "new";
  added.s_m = 60.0;
  faster.agents.push_back(added);
  ids.clear();
  World w3(faster, w2, &ids);
  ASSERT_EQ(w3.num_agents(), 3);
  EXPECT_NEAR(w3.agent(1).s_m, 25.0, 1e-9);  // back by 3 m (s_m 23 -> 20)
  EXPECT_EQ(w3.agent(1).speed_mps, 8.0);
  EXPECT_NEAR(w3.agent(2).s_m, 60.0, 1e-12);
  EXPECT_EQ(w3.agent(0).s_m, 150.0);  // the box is new again: at its s_m
  w3.step(0.1, 0.0);
  EXPECT_NEAR(w3.agent(1).s_m, 25.8, 1e-9);
}

TEST(MidRunEdit, EditsTheCurrentInstantCannotTakeAreRefusedNamingTheField) {
  const auto scenario = box_scenario();
  const json doc = scenario_to_json(*scenario);
  auto refused = [&](const char* patch) -> ScenarioError {
    try {
      prepare_edit(*scenario, doc, json::parse(patch));
    } catch (const ScenarioError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted: " << patch;
    return ScenarioError("", "", "");
  };
  ScenarioError e = refused(R"([{"op": "replace", "path": "/ego/s_m", "value": 50}])");
  EXPECT_EQ(e.path, "/patch/0/value");
  EXPECT_NE(e.reason.find("/ego/s_m: cannot change from the current instant"), std::string::npos)
      << e.reason;
  e = refused(R"([{"op": "replace", "path": "/agents/0/existence_probability", "value": 1.5}])");
  EXPECT_EQ(e.path, "/patch/0/value");
  EXPECT_NE(e.reason.find("/agents/0/existence_probability: must be a probability in [0, 1]"),
            std::string::npos)
      << e.reason;
  e = refused(R"([{"op": "replace", "path": "/agents/0/s_m", "value": 1},
                  {"op": "replace", "path": "/agents/7/s_m", "value": 1}])");
  EXPECT_EQ(e.path, "/patch/1/path");
  e = refused(R"([{"op": "jump", "path": "/agents/0/s_m"}])");
  EXPECT_EQ(e.path, "/patch/0/op");
  e = refused(R"([{"op": "replace", "path": "/agents/0/s_m"}])");
  EXPECT_EQ(e.path, "/patch/0/value");
  e = refused(R"([{"op": "remove", "path": "/routes/0"}])");
  EXPECT_EQ(e.path.rfind("/patch", 0), 0u) << e.path;
  e = refused(R"({"op": "remove"})");
  EXPECT_EQ(e.path, "/patch");
  e = refused(R"([{"op": "test", "path": "/agents/0/s_m", "value": 3}])");
  EXPECT_EQ(e.path, "/patch/0/value");
}

TEST(MidRunEdit, ARunWithEditsReplaysExactlyFromItsLog) {
  const auto scenario = box_scenario();
  ClosedLoopRun loop(scenario);
  auto patch = [&](const std::string& text) {
    loop.apply(prepare_edit(loop.scenario(), loop.document(), json::parse(text)));
  };
  while (!loop.done()) {
    const int i = loop.replans();
    if (i == 3)
      loop.apply(prepare_edit(loop.scenario(), loop.document(), move_box_ahead(loop, 15)));
    if (i == 6) {
      patch(R"([{"op": "replace", "path": "/agents/0/existence_probability", "value": 0.6},
                {"op": "add", "path": "/agents/-", "value": {"id": "walker", "route": "s_road",
                 "s_m": 60, "d_m": -2, "speed_mps": 1}}])");
    }
    if (i == 9) patch(R"([{"op": "replace", "path": "/config/horizon/num_steps", "value": 50}])");
    if (i == 12) patch(R"([{"op": "remove", "path": "/agents/1"}])");
    loop.replan();
  }
  const RunResult run = loop.result();
  ASSERT_EQ(run.edits.size(), 4u);
  const json log = json::parse(run_log_text(*scenario, run));
  ASSERT_EQ(log["edits"].size(), 4u);
  EXPECT_EQ(log["edits"][2]["before_replan"], 9);
  EXPECT_EQ(log["edits"][2]["warm_start"]["kept"], false);
  const ReplayedRun replay = replay_run_log(log);
  ASSERT_EQ(replay.run.steps.size(), run.steps.size());
  ASSERT_EQ(replay.run.edits.size(), run.edits.size());
  for (size_t i = 0; i < run.steps.size(); ++i) {
    EXPECT_EQ(replan_record_difference(log["steps"][i], step_to_json(replay.run, int(i))), "")
        << "replan " << i;
  }
  // The comparison can fail: an edit replayed one replan later changes the plans from there.
  json late = log;
  late["edits"][1]["before_replan"] = 7;
  const ReplayedRun other = replay_run_log(late);
  EXPECT_EQ(replan_record_difference(log["steps"][5], step_to_json(other.run, 5)), "");
  EXPECT_NE(replan_record_difference(log["steps"][6], step_to_json(other.run, 6)), "");
}

}  // namespace
}  // namespace dtmpc
