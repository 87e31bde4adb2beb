#include "dtmpc/planner/braking_reference.h"

#include <algorithm>
#include <array>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/route/mpcc.h"

namespace dtmpc {

std::vector<std::array<double, 2>> braking_reference_contouring(const Planner& planner,
                                                                const std::vector<double>& x0,
                                                                const std::vector<double>& pinned) {
  const RunConfig& config = planner.config();
  const OcpOptions& o = config.ocp;
  const Route& route = planner.route();
  const int nx = planner.state_dim();
  const int nu = Planner::input_dim();
  const int k = o.pinned_steps;
  const int s_index = StateIndex::s(nx);
  std::vector<std::array<double, 2>> errors;
  errors.reserve(o.num_steps + 1);
  std::vector<double> x = x0, next(nx);
  const auto record = [&] {
    const ContouringErrors<double> e =
        mpcc_errors(x[StateIndex::kX], x[StateIndex::kY], route.reference_point(x[s_index]));
    errors.push_back({e.e_lon, e.e_lat});
  };
  record();
  for (int i = 0; i < o.num_steps; ++i) {
    std::vector<double> u;
    if (i < k) {
      u.assign(pinned.begin() + i * nu, pinned.begin() + (i + 1) * nu);
    } else {
      // route_following_input clips the deceleration at -v / t_s: the
      // rollout stops at standstill and stays there (a = 0, v = 0).
      u = planner.route_following_input(x, o.accel_min_mps2);
      u[InputIndex::kSDot] = 0.0;
    }
    step_vehicle(config.loop.planner_model, o, x.data(), u.data(), next.data());
    if (i >= k) {
      // s follows the projection of the position, never backwards and not
      // faster than the s_dot bound: s_{i+1} = s_i + s_dot t_s exactly.
      const double foot =
          route.cartesian_to_frenet(next[StateIndex::kX], next[StateIndex::kY], x[s_index], 10.0).s;
      const double s_dot =
          std::clamp((foot - x[s_index]) / o.sample_time_s, 0.0, o.max_progress_mps);
      next[s_index] = x[s_index] + s_dot * o.sample_time_s;
    }
    x = next;
    record();
  }
  return errors;
}

}  // namespace dtmpc
