// OCP construction for the point_mass model (see ocp_builder_impl.h).

#include "ocp_builder_impl.h"

namespace dtmpc::internal {

OcpProblem build_point_mass(const OcpOptions& o, const OcpScene& scene,
                            const OcpInitialState& initial, const Plan& guess) {
  Mpcc<PointMass> model;
  model.base.params = o.vehicle;
  return build_typed(model, parse_vehicle_model("point_mass"), o, scene, initial, guess);
}

void rollout_point_mass(const OcpOptions& o, Plan* plan) {
  Mpcc<PointMass> model;
  model.base.params = o.vehicle;
  rollout_typed(model, o, plan);
}

}  // namespace dtmpc::internal
