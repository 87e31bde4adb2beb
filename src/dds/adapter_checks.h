#pragma once
// Shared by the adapter's translation units (adapter.cc: inputs; plan_adapter.cc: the plan): the
// field checks that name the field and the reason, and the stamped-message pieces.

#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "dtmpc/dds/adapter.h"

#include "idl_util.h"

namespace dtmpc::dds::internal {

inline std::string format(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// Each check returns false and writes "<field> <reason>" when it fails.
class Check {
 public:
  explicit Check(std::string* error) : error_(error) {}
  bool fail(const std::string& field, const std::string& reason) {
    if (error_ != nullptr) *error_ = field + " " + reason;
    return false;
  }
  bool finite(const std::string& field, double v) {
    return std::isfinite(v) || fail(field, "must be finite, got " + format(v));
  }
  bool non_negative(const std::string& field, double v) {
    return (std::isfinite(v) && v >= 0.0) ||
           fail(field, "must be finite and >= 0, got " + format(v));
  }
  bool positive(const std::string& field, double v) {
    return (std::isfinite(v) && v > 0.0) || fail(field, "must be finite and > 0, got " + format(v));
  }
  bool probability(const std::string& field, double v) {
    return (v >= 0.0 && v <= 1.0) || fail(field, "must lie in [0, 1], got " + format(v));
  }
  bool stamp(const std::string& field, const builtin_interfaces_msg_dds__Time_& t) {
    return t.nanosec < 1'000'000'000u ||
           fail(field + ".nanosec", "must be < 1000000000, got " + std::to_string(t.nanosec));
  }
  template <class Seq>
  bool all_finite(const std::string& field, const Seq& seq) {
    const auto v = view(seq);
    for (size_t i = 0; i < v.size(); ++i) {
      if (!finite(field + "[" + std::to_string(i) + "]", v[i])) return false;
    }
    return true;
  }

 private:
  std::string* error_;
};

inline std_msgs_msg_dds__Header_ header(double t_s, const std::string& frame_id) {
  return {to_stamp(t_s), dup(frame_id)};
}

inline geometry_msgs_msg_dds__Point_ point(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

}  // namespace dtmpc::dds::internal
