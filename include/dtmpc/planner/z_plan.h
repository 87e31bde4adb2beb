#pragma once
// The Z-plan (paper Section IV-A/B): full braking along the route from the end of the committed
// segment, support point 2k, with its Gaussian stop position (Lemma 1, Lemma 2). What the vehicle
// executes when a replan fails; the chance constraints of the OCP keep its stop quantile clear.

#include <vector>

#include <Eigen/Core>

#include "dtmpc/ocp/ocp_options.h"
#include "dtmpc/ocp/trajectory.h"
#include "dtmpc/route/route.h"

namespace dtmpc {

struct ZPlan {
  int start_index = 0;                ///< support point 2k of the plan the braking starts from
  double start_s_m = 0.0;             ///< the ego's reference point along the route there [m]
  double start_speed_mps = 0.0;       ///< its speed there, clipped at 0 [m/s]
  double stop_s_m = 0.0;              ///< mean stop position of the ego's front [m] (Lemma 2)
  double stop_sigma_m = 0.0;          ///< its standard deviation [m] (Lemma 1, Lemma 2)
  std::vector<Eigen::Vector2d> path;  ///< positions every t_s until standstill
};

/// The Z-plan of branch 0 of `plan` (state layout of the MPCC model with state dimension `nx`,
/// s last) under o.ego_stop: from support point 2k at s_0 with speed v_0 (a = decel_mps2),
///   stop_s_m     = F_stop(s_0 + L / 2, v_0, a) = s_0 + L / 2 + v_0^2 / (2 a),
///   stop_sigma_m = sqrt(sigma_s^2 + (v_0 / a)^2 sigma_v^2 + (v_0^2 / (2 a^2))^2 sigma_a^2),
/// (stop_position, stop_position_variance) and the path s(t) = s_0 + v_0 t - a t^2 / 2 on the
/// route's centre line every t_s until t = v_0 / a (then the standstill point), at most 1000
/// samples apart from the last.
ZPlan make_z_plan(const Plan& plan, int nx, const OcpOptions& o, const Route& route);

}  // namespace dtmpc
