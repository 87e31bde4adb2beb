// A rejected replan is not full braking when the previous plan is still safe: the planner
// re-checks the previous committed plan's continuation against the current perception and
// commits it (PlannerStep::continued); the Z-plan is the last resort, when the continuation
// fails the same verdict (planner/plan_verdict.h).

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/faults.h"

namespace dtmpc {
namespace {

/// follow_drive cruising behind its lead (no braking before 5 s), the budget in iterations.
Scenario cruise() {
  return load_scenario("follow_drive", {"loop.duration_s=3.0", "solver.budget_mode=iterations",
                                        "solver.time_budget_s=2.0"});
}

/// The ticks the inputs of replan j executed (the pinned inputs of replan j + 1).
std::vector<const Tick*> ticks_after(const RunResult& run, int j) {
  std::vector<const Tick*> out;
  const ReplanContext& c = run.contexts.at(j + 1);
  for (int t = c.first_tick; t < c.first_tick + c.num_ticks; ++t) out.push_back(&run.ticks[t]);
  return out;
}

TEST(Continuation, ARejectedReplanKeepsExecutingThePreviousPlan) {
  const Scenario sc = cruise();
  constexpr int kFailing = 5;
  const RunResult run =
      run_closed_loop(sc, {}, {}, fault_hooks(sc, {{Fault::kBudgetExhausted, kFailing, 1000}}));
  const int k = sc.config.ocp.pinned_steps;
  const PlannerStep& failed = run.steps.at(kFailing);
  const PlannerStep& previous = run.steps.at(kFailing - 1);
  ASSERT_TRUE(previous.solved) << previous.note;
  EXPECT_FALSE(failed.solved);
  EXPECT_EQ(failed.summary.status, SolveStatus::kTimeLimit);
  ASSERT_TRUE(failed.continued) << failed.note;
  EXPECT_EQ(run.summary.continued_replans, 1);
  EXPECT_EQ(run.summary.fallback_steps, 0) << "no tick of the run is the Z-plan";
  // What executes after the failed replan is the previous plan's next segment, u_2k..u_3k-1,
  // not the Z-plan's full braking.
  const std::vector<const Tick*> ticks = ticks_after(run, kFailing);
  ASSERT_EQ(static_cast<int>(ticks.size()), k);
  for (int i = 0; i < k; ++i) {
    EXPECT_FALSE(ticks[i]->fallback);
    const double* u = previous.plan.input(0, 2 * k + i);
    EXPECT_NEAR(ticks[i]->accel_mps2, u[InputIndex::kAccel], 1e-12) << "tick " << i;
    EXPECT_NEAR(ticks[i]->delta_rad, u[InputIndex::kDelta], 1e-12) << "tick " << i;
    EXPECT_GT(ticks[i]->accel_mps2, -1.0) << "the cruise does not brake";
  }
  // Its Z-plan is feasible for the perception of the failed replan.
  EXPECT_GE(failed.evaluation.z_plan_margin_m, 0.0);
  // The replan after it is accepted again.
  EXPECT_TRUE(run.steps.at(kFailing + 1).solved) << run.steps.at(kFailing + 1).note;
}

TEST(Continuation, TheContinuationIsReCheckedAgainstTheCurrentPerception) {
  // The same failing replan, but its perception reports a stopped car 12 m ahead of the ego in
  // its lane: driving on as planned would leave no room for the Z-plan behind it, so the
  // continuation is rejected and the loop brakes on the Z-plan.
  Scenario sc = cruise();
  constexpr int kFailing = 5;
  LoopHooks hooks = fault_hooks(sc, {{Fault::kBudgetExhausted, kFailing, 1000}});
  int replan = 0;
  const RouteSpec& route = sc.route(sc.ego.route);
  hooks.perception_filter = [&, replan](Perception* p) mutable {
    if (replan++ != kFailing) return true;
    const double s = route.route->cartesian_to_frenet(p->ego_state[0], p->ego_state[1]).s + 12.0;
    PerceivedObject o;
    o.id = o.group = "stopped";
    o.route = route.id;
    o.s_on_route_m = s;
    const Eigen::Vector2d xy = route.route->frenet_to_cartesian(s, 0.0);
    o.x_m = xy.x();
    o.y_m = xy.y();
    o.heading_rad = route.route->heading(s);
    o.covariance = Eigen::Matrix2d::Identity() * 0.04;
    p->objects.push_back(o);
    return true;
  };
  const RunResult run = run_closed_loop(sc, {}, {}, hooks);
  const PlannerStep& failed = run.steps.at(kFailing);
  EXPECT_FALSE(failed.solved);
  EXPECT_FALSE(failed.continued) << failed.note;
  EXPECT_NE(failed.note.find("continuation is rejected"), std::string::npos) << failed.note;
  for (const Tick* t : ticks_after(run, kFailing)) {
    EXPECT_TRUE(t->fallback);
    EXPECT_LT(t->accel_mps2, -9.0) << "the Z-plan brakes fully";
  }
}

}  // namespace
}  // namespace dtmpc
