#pragma once
// Shared by the adapter's translation units (adapter.cc: inputs; plan_adapter.cc: the plan): the
// field checks that name the field and the reason, and the stamped-message pieces.

#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "dtmpc/dds/stamp.h"
#include "dtmpc/dds/types.h"
#include "dtmpc/environment/field_check.h"

#include "idl_util.h"

namespace dtmpc::dds::internal {

inline std::string format(double v) { return format_field_value(v); }

/// The environment's field checks (environment/field_check.h) plus the message-level ones.
class Check : public FieldCheck {
 public:
  using FieldCheck::FieldCheck;
  bool stamp(const std::string& field, const builtin_interfaces_msg_dds__Time_& t) {
    return t.nanosec < 1'000'000'000u ||
           fail(field + ".nanosec", "must be < 1000000000, got " + std::to_string(t.nanosec));
  }
  /// Every element finite; the first that is not is named field[i]. The name is only built
  /// then: a Plan holds about a thousand numbers, checked on the DDS loop's path.
  template <class Seq>
  bool all_finite(const std::string& field, const Seq& seq) {
    const auto v = view(seq);
    for (size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) return finite(field + "[" + std::to_string(i) + "]", v[i]);
    }
    return true;
  }
};

inline std_msgs_msg_dds__Header_ header(double t_s, const std::string& frame_id) {
  return {to_stamp(t_s), dup(frame_id)};
}

inline geometry_msgs_msg_dds__Point_ point(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

}  // namespace dtmpc::dds::internal
