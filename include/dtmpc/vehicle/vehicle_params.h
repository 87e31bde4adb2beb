#pragma once
// Vehicle parameters shared by all vehicle models (paper Section V-B).

#include <string>

namespace dtmpc {

/// Geometry, inertia and tyre parameters of the ego vehicle. Defaults describe
/// a mid-size passenger car. Units in the names.
struct VehicleParams {
  double length_m = 4.5;                         ///< body length
  double width_m = 1.8;                          ///< body width
  double lf_m = 1.2;                             ///< centre of gravity to front axle
  double lr_m = 1.5;                             ///< centre of gravity to rear axle
  double mass_kg = 1500.0;                       ///< mass (dynamic bicycle)
  double yaw_inertia_kgm2 = 2500.0;              ///< yaw moment of inertia I_z (dynamic bicycle)
  double cornering_stiffness_front_npr = 8.0e4;  ///< C_f [N/rad] (linear tyre)
  double cornering_stiffness_rear_npr = 1.0e5;   ///< C_r [N/rad] (linear tyre)
  double max_steer_rad = 0.6;                    ///< |delta| bound
  /// Speed floor [m/s] inside the tyre slip angles of the dynamic bicycle
  /// (v_x is replaced by sqrt(v_x^2 + v^2_floor)), which keeps the model
  /// defined at standstill.
  double dynamic_speed_floor_mps = 1.0;

  double wheelbase_m() const { return lf_m + lr_m; }

  /// Whether every field is finite and physically meaningful; on failure
  /// names the first offending field in *error.
  bool IsValid(std::string* error) const;

  bool operator==(const VehicleParams&) const = default;
};

}  // namespace dtmpc
