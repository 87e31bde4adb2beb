// The replanning OCP is feasible by construction at and near standstill
// (planner/braking_reference.h): a parked vehicle whose measured lateral
// offset lies outside the corridor cannot return into it, and before the
// contouring bounds were widened to contain the braking rollout Ipopt ended
// such replans as infeasible (follow_drive with sensor seeds 11-13, parked
// behind the stopped lead). While the vehicle moves inside the corridor the
// paper's bounds are unchanged.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/planner/braking_reference.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc {
namespace {

// follow_drive (corridor half-width 0.5 m) at t = 10 s with seed 11: the ego
// parked 3.8 m behind the stopped lead, turned 22 degrees to the right, its
// measured offset 0.56 m right of the centerline; the pinned inputs of the
// previous plan (steering right, creeping at 2 mm/s^2).
struct ParkedOutsideTheCorridor {
  Scenario scenario = load_scenario("follow_drive");
  std::vector<double> x0 = {91.80586389838774, -0.559862957238146, -0.3912440153989128, 0.0,
                            91.80586389838774};
  std::vector<double> pinned = {-0.3823652323568225, 0.001979119140247278,  0.0026663042625521315,
                                -0.378558551288939,  0.0006153705985298154, 0.002669231037749184};
  Perception perception() const {
    Perception p;
    p.time_s = 10.0;
    p.ego_state = {x0[0], x0[1], x0[2], x0[3]};
    p.ego_visible_m = 101.0;
    PerceivedObject lead;
    lead.id = "lead";
    lead.route = "road";
    lead.group = "lead";
    lead.x_m = 100.125;  // 45 m + 9 m/s * 5 s + (9 m/s)^2 / (2 * 4 m/s^2)
    lead.s_on_route_m = 100.125;
    lead.covariance = Eigen::Matrix2d::Identity() * 0.04;
    p.objects.push_back(lead);
    return p;
  }
};

TEST(Standstill, ParkedOutsideTheCorridorIsNotInfeasible) {
  const ParkedOutsideTheCorridor c;
  ASSERT_GT(std::abs(c.x0[1]), c.scenario.config.ocp.corridor_half_width_m);
  Planner planner(c.scenario, make_solver("ipopt", backend_options(c.scenario.config)));
  const PlannerStep step = planner.replan(10.0, c.x0, c.pinned, c.perception());
  EXPECT_NE(step.summary.status, SolveStatus::kInfeasible) << step.summary.message;
  EXPECT_TRUE(step.solved) << step.note << ": " << step.summary.message;
  EXPECT_LE(step.evaluation.max_violation[static_cast<int>(ConstraintFamily::kDynamics)], 1e-6);
  // The plan stays parked (the lead is 3.8 m ahead).
  EXPECT_LT(step.plan.state(0, step.plan.layout.num_steps)[StateIndex::kV], 0.5);
  EXPECT_EQ(static_cast<int>(step.scene.reference_contouring.size()),
            c.scenario.config.ocp.num_steps + 1);
  // Moving (above kNearStandstillMps), the same offset keeps the configured
  // bounds: the vehicle can steer back.
  std::vector<double> moving = c.x0;
  moving[StateIndex::kV] = 2.0 * kNearStandstillMps;
  moving[StateIndex::kPsi] = 0.0;
  Planner fresh(c.scenario, make_solver("ipopt", backend_options(c.scenario.config)));
  EXPECT_TRUE(
      fresh.replan(10.0, moving, c.pinned, c.perception()).scene.reference_contouring.empty());
}

TEST(Standstill, TheCorridorWidensOnlyToContainTheBrakingRollout) {
  const ParkedOutsideTheCorridor c;
  const OcpOptions& o = c.scenario.config.ocp;
  const Planner planner(c.scenario, make_solver("ipopt", backend_options(c.scenario.config)));
  // Parked: the rollout keeps the pose, so every stage's lateral bound moves
  // out to the measured offset plus the margin; the lag bound is unchanged.
  const auto parked = braking_reference_contouring(planner, c.x0, c.pinned);
  ASSERT_EQ(static_cast<int>(parked.size()), o.num_steps + 1);
  for (int i = 0; i <= o.num_steps; ++i) {
    const auto lateral = widened_contouring_bounds(o.corridor_half_width_m, parked[i][0]);
    EXPECT_GT(lateral[1], 0.559 + kReferenceContouringMarginM - 0.01) << i;  // e_lon = -d
    EXPECT_EQ(lateral[0], -o.corridor_half_width_m) << i;
    const auto lag = widened_contouring_bounds(o.max_lag_m, parked[i][1]);
    EXPECT_EQ(lag[0], -o.max_lag_m) << i;
    EXPECT_EQ(lag[1], o.max_lag_m) << i;
  }
  // Driving at 12 m/s inside the corridor, the rollout stays inside: no
  // bound would change (and the planner does not widen above
  // kNearStandstillMps anyway).
  const std::vector<double> driving = {20.0, 0.1, 0.0, 12.0, 20.0};
  const std::vector<double> cruise = {0.0, 0.0, 12.0, 0.0, 0.0, 12.0};
  for (const auto& e : braking_reference_contouring(planner, driving, cruise)) {
    const auto lateral = widened_contouring_bounds(o.corridor_half_width_m, e[0]);
    EXPECT_EQ(lateral[0], -o.corridor_half_width_m);
    EXPECT_EQ(lateral[1], o.corridor_half_width_m);
    const auto lag = widened_contouring_bounds(o.max_lag_m, e[1]);
    EXPECT_EQ(lag[0], -o.max_lag_m);
    EXPECT_EQ(lag[1], o.max_lag_m);
  }
}

TEST(Standstill, FollowDriveSeedsThatParkedOutsideTheCorridorReplanFeasibly) {
  // Seeds 11, 12 and 13, one at a time, with a budget large enough for Ipopt
  // to decide (in the deterministic mode: 2 s stand for max_iterations).
  for (const char* seed : {"11", "12", "13"}) {
    SCOPED_TRACE(std::string("sensor.seed=") + seed);
    const RunResult r = run_closed_loop(
        load_scenario("follow_drive", {std::string("sensor.seed=") + seed,
                                       "solver.budget_mode=iterations", "solver.time_budget_s=2"}));
    int infeasible = 0;
    for (const PlannerStep& s : r.steps) infeasible += s.summary.status == SolveStatus::kInfeasible;
    EXPECT_EQ(infeasible, 0);
    EXPECT_EQ(r.summary.infeasible_replans, infeasible);
    EXPECT_EQ(r.summary.collisions, 0);
    int parked = 0;
    for (const PlannerStep& s : r.steps) {
      if (s.x0[StateIndex::kV] >= 0.5) continue;
      ++parked;
      EXPECT_TRUE(s.solved) << "t = " << s.time_s << ": " << s.note;
    }
    EXPECT_GT(parked, 5) << "the ego parks behind the lead";
  }
}

}  // namespace
}  // namespace dtmpc
