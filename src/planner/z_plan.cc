// The Z-plan of a plan (Section IV-B): full braking along the route from the
// end of the committed segment, and the inputs that execute it.

#include "dtmpc/planner/z_plan.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dtmpc/planner/planner.h"
#include "dtmpc/safety/chance_constraints.h"

namespace dtmpc {

std::vector<double> Planner::z_plan_inputs(std::vector<double> x, int count) const {
  std::vector<double> out;
  std::vector<double> next(nx_);
  for (int i = 0; i < count; ++i) {
    const std::vector<double> u = route_following_input(x, -config_.ocp.ego_stop.decel_mps2);
    out.insert(out.end(), u.begin(), u.end());
    step_vehicle(config_.loop.planner_model, config_.ocp, x.data(), u.data(), next.data());
    next[StateIndex::kV] = std::max(0.0, next[StateIndex::kV]);
    x = next;
  }
  return out;
}

ZPlan make_z_plan(const Plan& plan, int nx, const OcpOptions& o, const Route& route) {
  ZPlan z;
  z.start_index = plan.layout.safety_end();
  const double* x = plan.state(0, z.start_index);
  z.start_s_m = x[StateIndex::s(nx)];
  z.start_speed_mps = std::max(0.0, x[StateIndex::kV]);
  const double front = z.start_s_m + 0.5 * o.vehicle.length_m;
  z.stop_s_m = stop_position(front, z.start_speed_mps, o.ego_stop);
  z.stop_sigma_m = std::sqrt(stop_position_variance(z.start_speed_mps, o.ego_stop));
  const double a = o.ego_stop.decel_mps2;
  const double t_stop = z.start_speed_mps / a;
  // Drawn every t_s; the sample count is capped so that a wild speed from a
  // failed solve cannot make this loop long (at 40 m/s: 43 samples).
  constexpr double kMaxSamples = 1000.0;
  const double dt = std::max(o.sample_time_s, t_stop / kMaxSamples);
  for (double t = 0.0;; t += dt) {
    const double tt = std::min(t, t_stop);
    const double s = z.start_s_m + z.start_speed_mps * tt - 0.5 * a * tt * tt;
    z.path.push_back(route.frenet_to_cartesian(s, 0.0));
    if (t >= t_stop) break;
  }
  return z;
}

}  // namespace dtmpc
