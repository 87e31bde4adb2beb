#pragma once
// builtin_interfaces/Time, the stamp of every dtmpc message: t = sec + nanosec 1e-9 [s] on the
// simulation or measurement clock.

#include "dtmpc/dds/types.h"

namespace dtmpc::dds {

/// builtin_interfaces/Time of t [s] (rounded to the nanosecond) and back.
builtin_interfaces_msg_dds__Time_ to_stamp(double t_s);
double from_stamp(const builtin_interfaces_msg_dds__Time_& stamp);

}  // namespace dtmpc::dds
