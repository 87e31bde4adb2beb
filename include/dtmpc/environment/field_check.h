#pragma once
// Field checks shared by every decoder of the planner's inputs (Perception::IsValid, the DDS
// adapter): each check returns false and writes "<field> <reason>" to the error string when the
// value is refused, so the message names the field and why.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

namespace dtmpc {

/// The shortest text that reads back as `v` for typical values (ostream default precision).
inline std::string format_field_value(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

class FieldCheck {
 public:
  /// `error` may be null (then only the verdict is returned).
  explicit FieldCheck(std::string* error) : error_(error) {}

  bool fail(const std::string& field, const std::string& reason) {
    if (error_ != nullptr) *error_ = field + " " + reason;
    return false;
  }
  bool finite(const std::string& field, double v) {
    return std::isfinite(v) || fail(field, "must be finite, got " + format_field_value(v));
  }
  bool non_negative(const std::string& field, double v) {
    return (std::isfinite(v) && v >= 0.0) ||
           fail(field, "must be finite and >= 0, got " + format_field_value(v));
  }
  bool positive(const std::string& field, double v) {
    return (std::isfinite(v) && v > 0.0) ||
           fail(field, "must be finite and > 0, got " + format_field_value(v));
  }
  bool probability(const std::string& field, double v) {
    return (v >= 0.0 && v <= 1.0) ||
           fail(field, "must lie in [0, 1], got " + format_field_value(v));
  }
  /// Symmetric (to a relative 1e-9) positive semi-definite 2x2 matrix [m^2].
  bool covariance(const std::string& field, const Eigen::Matrix2d& c) {
    if (!c.allFinite()) return fail(field, "must be finite");
    const double scale = std::max(1.0, c.cwiseAbs().maxCoeff());
    if (std::abs(c(0, 1) - c(1, 0)) > 1e-9 * scale) {
      return fail(field, "must be symmetric, got off-diagonal " + format_field_value(c(0, 1)) +
                             " and " + format_field_value(c(1, 0)));
    }
    const double det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
    if (c(0, 0) < 0.0 || c(1, 1) < 0.0 || det < -1e-12 * scale * scale) {
      return fail(field, "must be positive semi-definite, got diagonal " +
                             format_field_value(c(0, 0)) + ", " + format_field_value(c(1, 1)) +
                             " and determinant " + format_field_value(det));
    }
    return true;
  }

 private:
  std::string* error_;
};

}  // namespace dtmpc
