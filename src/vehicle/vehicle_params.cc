#include "dtmpc/vehicle/vehicle_params.h"

#include <cmath>

namespace dtmpc {

bool VehicleParams::IsValid(std::string* error) const {
  const struct {
    const char* name;
    double value;
  } positive[] = {
      {"length_m", length_m},
      {"width_m", width_m},
      {"lf_m", lf_m},
      {"lr_m", lr_m},
      {"mass_kg", mass_kg},
      {"yaw_inertia_kgm2", yaw_inertia_kgm2},
      {"cornering_stiffness_front_npr", cornering_stiffness_front_npr},
      {"cornering_stiffness_rear_npr", cornering_stiffness_rear_npr},
      {"max_steer_rad", max_steer_rad},
      {"dynamic_speed_floor_mps", dynamic_speed_floor_mps},
  };
  for (const auto& p : positive) {
    if (!std::isfinite(p.value) || p.value <= 0.0) {
      if (error) *error = std::string(p.name) + " must be a finite number > 0";
      return false;
    }
  }
  if (max_steer_rad >= 1.5) {
    if (error) *error = "max_steer_rad must be below pi/2 (tan(delta) is singular there)";
    return false;
  }
  return true;
}

}  // namespace dtmpc
