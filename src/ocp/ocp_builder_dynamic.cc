// OCP construction for the dynamic model (see ocp_builder_impl.h).

#include "ocp_builder_impl.h"

namespace dtmpc::internal {

OcpProblem build_dynamic(const OcpOptions& o, const OcpScene& scene, const OcpInitialState& initial,
                         const Plan& guess) {
  Mpcc<DynamicBicycle> model;
  model.base.params = o.vehicle;
  return build_typed(model, parse_vehicle_model("dynamic"), o, scene, initial, guess);
}

void rollout_dynamic(const OcpOptions& o, Plan* plan) {
  Mpcc<DynamicBicycle> model;
  model.base.params = o.vehicle;
  rollout_typed(model, o, plan);
}

}  // namespace dtmpc::internal
