// OCP construction for the linear_kinematic model (see ocp_builder_impl.h).

#include "ocp_builder_impl.h"

namespace dtmpc::internal {

OcpProblem build_linear_kinematic(const OcpOptions& o, const OcpScene& scene,
                                  const OcpInitialState& initial, const Plan& guess) {
  Mpcc<LinearKinematicBicycle> model;
  model.base.params = o.vehicle;
  return build_typed(model, parse_vehicle_model("linear_kinematic"), o, scene, initial, guess);
}

void rollout_linear_kinematic(const OcpOptions& o, Plan* plan) {
  Mpcc<LinearKinematicBicycle> model;
  model.base.params = o.vehicle;
  rollout_typed(model, o, plan);
}

}  // namespace dtmpc::internal
