#pragma once
// The vehicle models dtmpc can plan and simulate with, by name (the models
// themselves are in vehicle/models.h). A plain enumeration, so that run
// configurations (scenario/config.h) can name a model without the OCP.

#include <string_view>

namespace dtmpc {

enum class VehicleModelKind {
  kPointMass,        ///< point mass with a curvature command (PointMass)
  kKinematic,        ///< kinematic bicycle (KinematicBicycle)
  kLinearKinematic,  ///< kinematic bicycle linearised about the warm start (LinearKinematicBicycle)
  kDynamic,          ///< dynamic bicycle with linear tyres, adds v_y and r (DynamicBicycle)
};
/// point_mass | kinematic | linear_kinematic | dynamic.
std::string_view to_string(VehicleModelKind kind);
/// Parses point_mass | kinematic | linear_kinematic | dynamic; throws
/// std::invalid_argument naming the value otherwise.
VehicleModelKind parse_vehicle_model(std::string_view name);

}  // namespace dtmpc
