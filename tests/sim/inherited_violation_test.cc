// A violation inherited from the start state is no reason to reject a plan
// (planner/plan_verdict.h): a replan that starts inside the enlarged ellipse
// of a car parked beside the ego plans its way out and is accepted, instead
// of ending in the fallback; a plan that would go deeper is not.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/planner/planner.h"
#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"
#include "dtmpc/uncertainty/quantile.h"

namespace dtmpc {
namespace {

// s_shape_free: the ego at walking pace on the straight start of the road (heading 0 along
// x), a parked car (4.5 m x 1.8 m) 2.7 m to its left with its centre `dx_m` ahead of the
// ego's: 0.9 m between the two bodies, inside the car's enlarged ellipse (its semi-minor
// axis sqrt(2) 0.9 + 1.645 sigma, plus the ego's circle radius and epsilon, is 2.97 m).
struct StartBesideAParkedCar {
  explicit StartBesideAParkedCar(double dx_m) : dx(dx_m) {}
  double dx = 0.0;
  Scenario scenario =
      load_scenario("s_shape_free", {"solver.budget_mode=iterations", "solver.time_budget_s=2.0"});
  std::vector<double> x0 = {8.0, 0.0, 0.0, 0.05, 8.0};
  Perception perception() const {
    Perception p;
    p.time_s = 0.0;
    p.ego_state = {x0[0], x0[1], x0[2], x0[3]};
    p.ego_visible_m = 100.0;
    PerceivedObject car;
    car.id = car.group = "parked";
    car.route = "s_road";
    car.x_m = x0[0] + dx;
    car.y_m = 2.7;
    car.s_on_route_m = car.x_m;
    car.covariance = Eigen::Matrix2d::Identity() * 0.04;
    p.objects.push_back(car);
    return p;
  }
  /// 1 - D of the ego's capsule at support point i of `step`'s plan against the parked car.
  double depth(const PlannerStep& step, int i) const {
    const OcpOptions& o = scenario.config.ocp;
    const ObjectPrediction& ob = step.scene.objects.at(0);
    const EllipseObstacle e =
        occupancy_ellipse(ob, ob.samples.at(i), chance_quantile(o.risk_alpha));
    const double* x = step.plan.state(0, i);
    return 1.0 - capsule_ellipse_distance(
                     x[0], x[1], x[2], EgoCircles::covering(o.vehicle.length_m, o.vehicle.width_m),
                     e, o.ellipse_epsilon_m);
  }
};

std::vector<double> hold(const Planner& planner, const std::vector<double>& x0) {
  std::vector<double> pinned;
  const std::vector<double> u = planner.hold_input(x0);
  for (int i = 0; i < planner.config().ocp.pinned_steps; ++i)
    pinned.insert(pinned.end(), u.begin(), u.end());
  return pinned;
}

TEST(InheritedViolation, AStartInsideTheEnlargedEllipsePlansAWayOut) {
  // The car's centre 1 m behind the ego's: driving on leaves its ellipse.
  const StartBesideAParkedCar c(-1.0);
  Planner planner(c.scenario, make_solver("ipopt", backend_options(c.scenario.config)));
  const PlannerStep step = planner.replan(0.0, c.x0, hold(planner, c.x0), c.perception());
  const int k = c.scenario.config.ocp.pinned_steps;
  const int end = 2 * k;
  // The start is inside the enlarged ellipse, and so are the support points the plan controls:
  // no plan can satisfy g_crc on k+1..2k.
  ASSERT_GT(c.depth(step, 0), 0.05);
  ASSERT_GT(c.depth(step, end), 0.0);
  EXPECT_LT(step.evaluation.min_collision_distance, 1.0);
  EXPECT_TRUE(step.solved) << step.note;
  EXPECT_FALSE(step.continued);
  // The accepted plan does not go deeper, and it drives on: out of the ellipse.
  for (int i = k + 1; i <= end; ++i) EXPECT_LE(c.depth(step, i), c.depth(step, k) + 1e-3) << i;
  const int N = step.plan.layout.num_steps;
  EXPECT_GT(step.plan.state(0, N)[StateIndex::kV], 1.0);
  EXPECT_LT(c.depth(step, N), 0.0) << "the plan leaves the ellipse";
}

TEST(InheritedViolation, APlanThatWouldGoDeeperIsNotAccepted) {
  // The car's centre 2 m ahead of the ego's: driving on would bring the ego closer to it.
  const StartBesideAParkedCar c(2.0);
  Planner planner(c.scenario, make_solver("ipopt", backend_options(c.scenario.config)));
  const PlannerStep step = planner.replan(0.0, c.x0, hold(planner, c.x0), c.perception());
  const int k = c.scenario.config.ocp.pinned_steps;
  ASSERT_GT(c.depth(step, 0), 0.05);
  if (step.solved) {
    for (int i = k + 1; i <= 2 * k; ++i) {
      EXPECT_LE(c.depth(step, i), c.depth(step, k) + 1e-3) << "support point " << i;
    }
  } else {
    EXPECT_NE(step.note.find("crc:parked"), std::string::npos) << step.note;
  }
}

}  // namespace
}  // namespace dtmpc
