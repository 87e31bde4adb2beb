#include "dtmpc/vehicle/model_kind.h"

#include <stdexcept>
#include <string>

namespace dtmpc {

std::string_view to_string(VehicleModelKind kind) {
  switch (kind) {
    case VehicleModelKind::kPointMass:
      return "point_mass";
    case VehicleModelKind::kKinematic:
      return "kinematic";
    case VehicleModelKind::kLinearKinematic:
      return "linear_kinematic";
    case VehicleModelKind::kDynamic:
      return "dynamic";
  }
  return "unknown";
}

VehicleModelKind parse_vehicle_model(std::string_view name) {
  if (name == "point_mass") return VehicleModelKind::kPointMass;
  if (name == "kinematic") return VehicleModelKind::kKinematic;
  if (name == "linear_kinematic") return VehicleModelKind::kLinearKinematic;
  if (name == "dynamic") return VehicleModelKind::kDynamic;
  throw std::invalid_argument("unknown vehicle model '" + std::string(name) +
                              "' (expected point_mass, kinematic, linear_kinematic or dynamic)");
}

}  // namespace dtmpc
