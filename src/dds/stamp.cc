#include "dtmpc/dds/stamp.h"

#include <cmath>
#include <cstdint>

namespace dtmpc::dds {

builtin_interfaces_msg_dds__Time_ to_stamp(double t_s) {
  const double sec = std::floor(t_s);
  auto ns = static_cast<int64_t>(std::llround((t_s - sec) * 1e9));
  auto s = static_cast<int64_t>(sec);
  if (ns >= 1'000'000'000) {
    ns -= 1'000'000'000;
    ++s;
  }
  return {static_cast<int32_t>(s), static_cast<uint32_t>(ns)};
}

double from_stamp(const builtin_interfaces_msg_dds__Time_& stamp) {
  return static_cast<double>(stamp.sec) + static_cast<double>(stamp.nanosec) / 1e9;
}

}  // namespace dtmpc::dds
