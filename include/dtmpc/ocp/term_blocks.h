#pragma once
// The blocks of the OCP's terms (ocp/terms.h) as the builder makes them, compiled
// once in the ocp library: FunctorBlock<F>'s value, Jacobian and Hessian passes
// (ceres::Jet<double, K> and nested Jet<Jet<double, KNL>, KNL>) are the most
// expensive code of the build to compile. Each is instantiated in one of
// src/ocp/term_blocks_*.cc (the model-independent terms together, the
// model-dependent ones per vehicle model, so the translation units compile in
// parallel); every other translation unit that includes this header (the
// builders, tests/ocp/block_test.cc) links to those instead of compiling its own.
// A block of any other functor is instantiated where it is used, as before.

#include "dtmpc/ocp/block.h"
#include "dtmpc/ocp/terms.h"
#include "dtmpc/vehicle/models.h"

namespace dtmpc {

// src/ocp/term_blocks_shared.cc
extern template class FunctorBlock<terms::Drive>;
extern template class FunctorBlock<terms::SteeringRate>;
extern template class FunctorBlock<terms::Mpcc>;
extern template class FunctorBlock<terms::CollisionCost>;
extern template class FunctorBlock<terms::Contouring>;
extern template class FunctorBlock<terms::CircleEllipse>;
extern template class FunctorBlock<terms::ChanceConstraint>;

// src/ocp/term_blocks_<model>.cc: h_dyn, J_comfort and a_lat of each vehicle model.
#define DTMPC_MODEL_TERM_BLOCKS(prefix, Model)                \
  prefix template class FunctorBlock<terms::Dynamics<Model>>; \
  prefix template class FunctorBlock<terms::Comfort<Model>>;  \
  prefix template class FunctorBlock<terms::LateralAcceleration<Model>>;

DTMPC_MODEL_TERM_BLOCKS(extern, Mpcc<PointMass>)
DTMPC_MODEL_TERM_BLOCKS(extern, Mpcc<KinematicBicycle>)
DTMPC_MODEL_TERM_BLOCKS(extern, Mpcc<LinearKinematicBicycle>)
DTMPC_MODEL_TERM_BLOCKS(extern, Mpcc<DynamicBicycle>)

}  // namespace dtmpc
