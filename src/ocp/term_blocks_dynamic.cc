// The term blocks of Mpcc<DynamicBicycle> (ocp/term_blocks.h), instantiated once.

#include "dtmpc/ocp/term_blocks.h"

namespace dtmpc {

DTMPC_MODEL_TERM_BLOCKS(, Mpcc<DynamicBicycle>)

}  // namespace dtmpc
