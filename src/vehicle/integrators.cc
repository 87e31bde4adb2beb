#include "dtmpc/vehicle/integrators.h"

#include <cmath>
#include <limits>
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

double stability_limit(Integrator integrator) {
  switch (integrator) {
    case Integrator::kRk4:
      return 2.785293563405282;
    case Integrator::kEuler:
      return 2.0;
  }
  throw std::invalid_argument("stability_limit: unknown integrator");
}

int stable_substeps(Integrator integrator, double dt_s, double rate_per_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("stable_substeps: dt_s must be finite and > 0");
  }
  if (!(rate_per_s >= 0.0) || !std::isfinite(rate_per_s)) {
    throw std::invalid_argument("stable_substeps: rate_per_s must be finite and >= 0");
  }
  const double n = std::ceil(dt_s * rate_per_s / stability_limit(integrator));
  if (n < 1.0) return 1;
  return n >= std::numeric_limits<int>::max() ? std::numeric_limits<int>::max()
                                              : static_cast<int>(n);
}

}  // namespace dtmpc
