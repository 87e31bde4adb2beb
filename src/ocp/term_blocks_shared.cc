// The model-independent term blocks of ocp/term_blocks.h, instantiated once.

#include "dtmpc/ocp/term_blocks.h"

namespace dtmpc {

template class FunctorBlock<terms::Drive>;
template class FunctorBlock<terms::SteeringRate>;
template class FunctorBlock<terms::Mpcc>;
template class FunctorBlock<terms::CollisionCost>;
template class FunctorBlock<terms::Contouring>;
template class FunctorBlock<terms::CircleEllipse>;
template class FunctorBlock<terms::ChanceConstraint>;

}  // namespace dtmpc
