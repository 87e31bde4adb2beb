#pragma once
// Small OCP instances for tests: straight and curved routes, obstacles,
// initial guesses that follow a route for every vehicle model.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/route/route.h"

namespace dtmpc::testing {

inline std::shared_ptr<const Route> straight_route(double length_m = 200.0) {
  return std::make_shared<Route>(RouteBuilder(0.0, 0.0, 0.0, 1.0).straight(length_m).build());
}

/// A route with a left and a right curve between straights (about 120 m):
/// straight 10 m, left arc R = 30 m over 0.8 rad, straight 10 m, right arc
/// R = 25 m over 0.6 rad, straight 60 m. Vertices every metre.
inline std::shared_ptr<const Route> curved_route() {
  return std::make_shared<Route>(RouteBuilder(0.0, 0.0, 0.0, 1.0)
                                     .straight(10.0)
                                     .arc(30.0, 0.8)
                                     .straight(10.0)
                                     .arc(25.0, -0.6)
                                     .straight(60.0)
                                     .build());
}

/// The spline knots of `route`: cumulative chord lengths of its vertices.
inline std::vector<double> route_knots(const Route& route) {
  std::vector<double> knots = {0.0};
  const auto& v = route.vertices();
  for (size_t i = 1; i < v.size(); ++i) knots.push_back(knots.back() + (v[i] - v[i - 1]).norm());
  return knots;
}

/// `s` moved, if needed, at least `gap_m` away from every knot of `route`.
/// The spline's third derivative jumps at the knots, so a central difference
/// of a second derivative taken across a knot is only first-order accurate;
/// derivative tests evaluate away from them.
inline double away_from_knots(const Route& route, double s, double gap_m = 0.02) {
  for (double k : route_knots(route)) {
    if (std::abs(s - k) < gap_m) return k + (s >= k ? gap_m : -gap_m);
  }
  return s;
}

/// A static obstacle centred at (x, y) predicted over N + 1 samples on `route`.
inline ObjectPrediction static_object(const Route& route, const std::string& id, double x, double y,
                                      int num_steps, double sigma_m = 0.3) {
  ObjectPrediction o;
  o.id = id;
  const FrenetPoint f = route.cartesian_to_frenet(x, y);
  for (int i = 0; i <= num_steps; ++i) {
    ObjectPrediction::Sample s;
    s.x_m = x;
    s.y_m = y;
    s.heading_rad = route.heading(f.s);
    s.covariance = Eigen::Matrix2d::Identity() * sigma_m * sigma_m;
    s.s_m = f.s;
    s.d_m = f.d;
    s.variance_lon_m2 = sigma_m * sigma_m;
    s.variance_lat_m2 = sigma_m * sigma_m;
    s.near_route = true;
    o.samples.push_back(s);
  }
  return o;
}

/// A vehicle driving along `route` at constant speed from (s0, d) [m], its
/// position uncertainty growing linearly in time; `follow` marks every
/// sample as ahead in the ego lane (follow-drive constraint).
inline ObjectPrediction moving_object(const Route& route, const std::string& id, double s0,
                                      double d, double speed_mps, int num_steps, double dt,
                                      bool follow) {
  ObjectPrediction o;
  o.id = id;
  for (int i = 0; i <= num_steps; ++i) {
    const double s = s0 + speed_mps * dt * i;
    const double sigma = 0.3 + 0.05 * i;
    const Eigen::Vector2d p = route.frenet_to_cartesian(s, d);
    ObjectPrediction::Sample smp;
    smp.x_m = p.x();
    smp.y_m = p.y();
    smp.heading_rad = route.heading(s);
    smp.speed_mps = speed_mps;
    smp.covariance = Eigen::Matrix2d::Identity() * sigma * sigma;
    smp.s_m = s;
    smp.d_m = d;
    smp.variance_lon_m2 = sigma * sigma;
    smp.variance_lat_m2 = sigma * sigma;
    smp.speed_along_mps = speed_mps;
    smp.near_route = true;
    smp.follow = follow;
    o.samples.push_back(smp);
  }
  return o;
}

/// Constant-speed plan along the x axis (kinematic MPCC state), all branches equal.
inline Plan straight_guess(const OcpOptions& o, int branches, double v, int nx = 5) {
  Plan plan;
  plan.layout = HorizonLayout{o.num_steps, o.pinned_steps, branches};
  plan.sample_time_s = o.sample_time_s;
  for (int m = 0; m < branches; ++m) {
    BranchTrajectory b(o.num_steps, nx, kMpccInputDim);
    for (int i = 0; i <= o.num_steps; ++i) {
      double* x = b.state(i);
      x[0] = v * o.sample_time_s * i;
      x[3] = v;
      x[StateIndex::s(nx)] = x[0];
    }
    for (int i = 0; i < o.num_steps; ++i) b.input(i)[2] = v;
    plan.branches.push_back(b);
    plan.weights.push_back(1.0 / branches);
    plan.maneuver_names.push_back("m" + std::to_string(m));
  }
  return plan;
}

/// MPCC state of `model` on `route` at arc length s with lateral offset d,
/// heading along the route and speed v (dynamic model: no lateral speed, the
/// yaw rate of the route curvature).
inline std::vector<double> route_state(VehicleModelKind model, const Route& route, double s,
                                       double d, double v) {
  const int nx = mpcc_state_dim(model);
  std::vector<double> x(nx, 0.0);
  const Eigen::Vector2d p = route.frenet_to_cartesian(s, d);
  x[StateIndex::kX] = p.x();
  x[StateIndex::kY] = p.y();
  x[StateIndex::kPsi] = route.heading(s);
  x[StateIndex::kV] = v;
  if (model == VehicleModelKind::kDynamic) x[5] = v * route.curvature(s);
  x[StateIndex::s(nx)] = s;
  return x;
}

/// A guess that drives along `route` from s0 with offset d: branch m at speed
/// v - m * dv (so that the branches differ), steering for the route
/// curvature, no acceleration, progress at the speed. The states are sampled
/// on the route (not rolled out), so the dynamics are nearly, not exactly, met.
inline Plan route_guess(VehicleModelKind model, const OcpOptions& o, const Route& route,
                        int branches, double s0, double d, double v, double dv = 1.0) {
  const int nx = mpcc_state_dim(model);
  const double L = o.vehicle.wheelbase_m();
  Plan plan;
  plan.layout = HorizonLayout{o.num_steps, o.pinned_steps, branches};
  plan.sample_time_s = o.sample_time_s;
  for (int m = 0; m < branches; ++m) {
    const double vm = v - m * dv;
    BranchTrajectory b(o.num_steps, nx, kMpccInputDim);
    for (int i = 0; i <= o.num_steps; ++i) {
      const std::vector<double> x = route_state(model, route, s0 + vm * o.sample_time_s * i, d, vm);
      std::copy(x.begin(), x.end(), b.state(i));
    }
    for (int i = 0; i < o.num_steps; ++i) {
      const double kappa = route.curvature(s0 + vm * o.sample_time_s * (i + 0.5));
      b.input(i)[InputIndex::kDelta] = std::atan(L * kappa);
      b.input(i)[InputIndex::kAccel] = 0.0;
      b.input(i)[InputIndex::kSDot] = vm;
    }
    plan.branches.push_back(b);
    plan.weights.push_back(1.0 / branches);
    plan.maneuver_names.push_back("m" + std::to_string(m));
  }
  return plan;
}

/// A scene on curved_route() with every kind of object and constraint, the
/// ego starting at arc length s0 [m]: object 0 a car parked half in the lane
/// 16 m ahead (in the costs of branch 0 only), object 1 a lead vehicle 14 m
/// ahead in the lane at 6 m/s (follow = true; costs of branch 1 only),
/// object 2 a cone beside the lane 7 m ahead (costs of branch 2 only); all
/// three are safety objects; a visibility limit 45 m and a yield stop 38 m
/// ahead, and a branch stop (ManeuverBranch::stop_before_s_m) 28 m ahead on
/// the last branch. Weights 0.5, 0.3,
/// 0.2 for up to three branches.
inline OcpScene rich_scene(const OcpOptions& o, int branches, double s0) {
  OcpScene scene;
  scene.route = curved_route();
  const Route& route = *scene.route;
  const int N = o.num_steps;
  const Eigen::Vector2d parked = route.frenet_to_cartesian(s0 + 16.0, 1.8);
  scene.objects.push_back(static_object(route, "parked", parked.x(), parked.y(), N));
  scene.objects.push_back(
      moving_object(route, "lead", s0 + 14.0, 0.0, 6.0, N, o.sample_time_s, true));
  const Eigen::Vector2d cone = route.frenet_to_cartesian(s0 + 7.0, -2.6);
  scene.objects.push_back(static_object(route, "cone", cone.x(), cone.y(), N, 0.2));
  const double weights[3] = {0.5, 0.3, 0.2};
  for (int m = 0; m < branches; ++m) {
    ManeuverBranch b;
    b.name = "branch" + std::to_string(m);
    b.weight = weights[m % 3];
    b.cost_objects = {m % 3};
    scene.maneuvers.push_back(b);
  }
  scene.maneuvers.back().stop_before_s_m = s0 + 28.0;
  scene.safety_objects = {0, 1, 2};
  scene.visible_until_s = s0 + 45.0;
  scene.yield_stop_s = s0 + 38.0;
  return scene;
}

/// x0 and the pinned inputs of branch 0 of `guess` (an OcpInitialState).
inline OcpInitialState initial_state_of(const Plan& guess) {
  OcpInitialState init;
  const BranchTrajectory& b = guess.branches.front();
  init.x0.assign(b.state(0), b.state(0) + b.nx);
  init.pinned.assign(b.inputs.begin(), b.inputs.begin() + guess.layout.pinned_steps * b.nu);
  return init;
}

}  // namespace dtmpc::testing
