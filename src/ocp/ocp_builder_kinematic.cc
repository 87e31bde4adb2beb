// OCP construction for the kinematic model (see ocp_builder_impl.h).

#include "ocp_builder_impl.h"

namespace dtmpc::internal {

OcpProblem build_kinematic(const OcpOptions& o, const OcpScene& scene,
                           const OcpInitialState& initial, const Plan& guess) {
  Mpcc<KinematicBicycle> model;
  model.base.params = o.vehicle;
  return build_typed(model, parse_vehicle_model("kinematic"), o, scene, initial, guess);
}

void rollout_kinematic(const OcpOptions& o, Plan* plan) {
  Mpcc<KinematicBicycle> model;
  model.base.params = o.vehicle;
  rollout_typed(model, o, plan);
}

}  // namespace dtmpc::internal
