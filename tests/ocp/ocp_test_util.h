#pragma once
// Small OCP instances for tests: straight and curved routes, obstacles.

#include <memory>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/route/route.h"

namespace dtmpc::testing {

inline std::shared_ptr<const Route> straight_route(double length_m = 200.0) {
  return std::make_shared<Route>(RouteBuilder(0.0, 0.0, 0.0, 1.0).straight(length_m).build());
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
      x[nx - 1] = x[0];
    }
    for (int i = 0; i < o.num_steps; ++i) b.input(i)[2] = v;
    plan.branches.push_back(b);
    plan.weights.push_back(1.0 / branches);
    plan.maneuver_names.push_back("m" + std::to_string(m));
  }
  return plan;
}

}  // namespace dtmpc::testing
