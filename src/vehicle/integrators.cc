#include "dtmpc/vehicle/integrators.h"

#include <string>

namespace dtmpc {

std::string_view to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::kRk4:
      return "rk4";
    case Integrator::kEuler:
      return "euler";
  }
  return "unknown";
}

Integrator parse_integrator(std::string_view name) {
  if (name == "rk4") return Integrator::kRk4;
  if (name == "euler") return Integrator::kEuler;
  throw std::invalid_argument("unknown integrator '" + std::string(name) +
                              "' (expected rk4 or euler)");
}

}  // namespace dtmpc
