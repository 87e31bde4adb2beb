// The term blocks of Mpcc<PointMass> (ocp/term_blocks.h), instantiated once.

#include "dtmpc/ocp/term_blocks.h"

namespace dtmpc {

DTMPC_MODEL_TERM_BLOCKS(, Mpcc<PointMass>)

}  // namespace dtmpc
