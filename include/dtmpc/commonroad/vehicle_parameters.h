#pragma once
// CommonRoad's vehicle parameters (the CommonRoad vehicle models, package
// commonroad-vehicle-models: parameters_vehicle1 / parameters_vehicle2) for
// the kinematic single-track model (KS) the CommonRoad judge checks and the
// body the imported ego has. The ego of an imported scenario is vehicle type
// 1, the Ford Escort, whose KS model the CommonRoad competition judges
// solutions with. Units: m, rad, m/s, m/s^2.

namespace dtmpc::commonroad {

struct VehicleParameters {
  int type = 1;
  double length_m = 0.0, width_m = 0.0;
  double a_m = 0.0;  ///< centre of gravity to the front axle
  double b_m = 0.0;  ///< centre of gravity to the rear axle
  double steering_min_rad = 0.0, steering_max_rad = 0.0;
  double steering_rate_min_radps = 0.0, steering_rate_max_radps = 0.0;
  double v_min_mps = 0.0, v_max_mps = 0.0;
  double v_switch_mps = 0.0;  ///< above it the positive acceleration limit is a_max v_switch / v
  double a_max_mps2 = 0.0;    ///< also the friction circle's radius
  double wheelbase_m() const { return a_m + b_m; }
};

/// Vehicle type 1: Ford Escort (lengths from feet: a = 2.9 ft, b = 4.95 ft).
inline constexpr VehicleParameters kFordEscort{1,      4.298, 1.674, 0.3048 * 2.9, 0.3048 * 4.95,
                                               -0.910, 0.910, -0.4,  0.4,          -13.9,
                                               45.8,   4.755, 11.5};
/// Vehicle type 2: BMW 320i.
inline constexpr VehicleParameters kBmw320i{
    2,    4.508, 1.610, 0.3048 * 3.793293, 0.3048 * 4.667707, -1.066, 1.066, -0.4, 0.4, -13.6,
    50.8, 7.319, 11.5};

/// The ego vehicle of an imported scenario (its body, axle distances and
/// steering limit; the solution files' and the judge's vehicle type).
inline constexpr const VehicleParameters& kEgoVehicle = kFordEscort;

}  // namespace dtmpc::commonroad
