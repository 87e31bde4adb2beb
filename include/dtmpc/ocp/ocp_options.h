#pragma once
// Everything that defines the optimal control problem of
// equ:decision_theoretic_opt_probl apart from the scene: horizon, model
// integration, cost weights, limits and safety parameters. Defaults are
// dtmpc's documented choices (scenarios/defaults.json mirrors them).

#include <string>

#include "dtmpc/costs/cost_terms.h"
#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/vehicle/integrators.h"
#include "dtmpc/vehicle/vehicle_params.h"

namespace dtmpc {

struct OcpOptions {
  // Horizon (Section VII: t_s = 0.1 s, t_h = 6 s, k = 2).
  double sample_time_s = 0.1;  ///< t_s
  int num_steps = 60;          ///< N = t_h / t_s
  int pinned_steps = 2;        ///< k

  // Vehicle model integration (Section V-B).
  Integrator integrator = Integrator::kRk4;
  int substeps = 1;  ///< integrator steps per t_s (the dynamic bicycle needs > 1 at low speed)
  VehicleParams vehicle;

  // Costs (Section V-C/V-D).
  DriveCost drive;
  ComfortCost comfort;
  MpccCost mpcc;
  double collision_weight = 100.0;  ///< w_coll
  /// Spread floor [m] added in quadrature to every projected object sigma in
  /// J_coll, so the erf terms have a usable slope around near-certain objects.
  double collision_sigma_floor_m = 1.0;
  /// dtmpc regularisation (not in the paper): w ((delta_i - delta_{i-1}) / t_s)^2.
  /// It keeps the steering well defined at standstill, where a_lat no longer
  /// depends on delta.
  double steering_rate_weight = 1.0;

  // Limits g_acc, g_cnt and input bounds (equ:decision_theoretic_opt_probl).
  double accel_min_mps2 = -8.0;     ///< lower bound on a (hard braking allowed)
  double accel_max_mps2 = 3.0;      ///< upper bound on a
  double lat_accel_max_mps2 = 5.0;  ///< |a_lat| bound (g_acc)
  double max_progress_mps = 40.0;   ///< upper bound on s_dot (s_dot >= 0)
  /// g_cnt on e_lon of eq:mpcc_error_lon, the offset along the route normal
  /// (the corridor half-width the centre of gravity may use).
  double corridor_half_width_m = 3.0;
  /// g_cnt on e_lat of eq:mpcc_error_lat, the offset along the tangent (lag).
  double max_lag_m = 2.0;

  // Safety constraints on 0..2k (Section IV-C, V-A).
  double risk_alpha = 0.05;                          ///< alpha; quantile phi^-1(1 - alpha)
  double standstill_gap_m = kDefaultStandstillGapM;  ///< s_min
  StopUncertainty ego_stop;                          ///< Z-plan of the ego (Lemma 1-2)
  double ellipse_epsilon_m = 0.2;                    ///< epsilon of eq:collision_ellipse
  /// Exact-penalty weight on the slack of each safety row (g_crc, g_chn):
  /// the problem stays feasible when a constraint cannot hold at the current
  /// state, and the slack is reported as a negative margin.
  double safety_slack_weight = 1.0e4;

  /// Whether every field is usable; names the first offending field.
  bool IsValid(std::string* error) const;

  bool operator==(const OcpOptions&) const = default;
};

}  // namespace dtmpc
