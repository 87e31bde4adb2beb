// The term blocks of Mpcc<KinematicBicycle> (ocp/term_blocks.h), instantiated once.

#include "dtmpc/ocp/term_blocks.h"

namespace dtmpc {

DTMPC_MODEL_TERM_BLOCKS(, Mpcc<KinematicBicycle>)

}  // namespace dtmpc
