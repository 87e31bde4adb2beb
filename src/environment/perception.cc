#include "dtmpc/environment/perception.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace dtmpc {
namespace {

std::string format(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Each check returns false and writes "<field> <reason>" when it fails.
class Checker {
 public:
  explicit Checker(std::string* error) : error_(error) {}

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
  /// Symmetric (to a relative 1e-9) positive semi-definite 2x2 matrix.
  bool covariance(const std::string& field, const Eigen::Matrix2d& c) {
    if (!c.allFinite()) return fail(field, "must be finite");
    const double scale = std::max(1.0, c.cwiseAbs().maxCoeff());
    if (std::abs(c(0, 1) - c(1, 0)) > 1e-9 * scale) {
      return fail(field, "must be symmetric, got off-diagonal " + format(c(0, 1)) + " and " +
                             format(c(1, 0)));
    }
    const double det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
    if (c(0, 0) < 0.0 || c(1, 1) < 0.0 || det < -1e-12 * scale * scale) {
      return fail(field, "must be positive semi-definite, got diagonal " + format(c(0, 0)) + ", " +
                             format(c(1, 1)) + " and determinant " + format(det));
    }
    return true;
  }

 private:
  std::string* error_;
};

}  // namespace

bool Perception::IsValid(std::string* error) const {
  Checker check(error);
  if (!check.finite("time_s", time_s)) return false;
  for (size_t i = 0; i < ego_state.size(); ++i) {
    if (!check.finite("ego_state[" + std::to_string(i) + "]", ego_state[i])) return false;
  }
  if (!check.non_negative("ego_visible_m", ego_visible_m)) return false;
  for (size_t i = 0; i < crossing_visible_m.size(); ++i) {
    if (!check.non_negative("crossing_visible_m[" + std::to_string(i) + "]",
                            crossing_visible_m[i])) {
      return false;
    }
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    const PerceivedObject& o = objects[i];
    const std::string at = "objects[" + std::to_string(i) + "].";
    if (o.id.empty()) return check.fail(at + "id", "must not be empty");
    if (!ids.insert(o.id).second) return check.fail(at + "id", "'" + o.id + "' is not unique");
    const bool ok = check.finite(at + "x_m", o.x_m) && check.finite(at + "y_m", o.y_m) &&
                    check.finite(at + "heading_rad", o.heading_rad) &&
                    check.non_negative(at + "speed_mps", o.speed_mps) &&
                    check.finite(at + "s_on_route_m", o.s_on_route_m) &&
                    check.covariance(at + "covariance", o.covariance) &&
                    check.non_negative(at + "sigma_speed_mps", o.sigma_speed_mps) &&
                    check.probability(at + "existence_probability", o.existence_probability) &&
                    check.positive(at + "length_m", o.length_m) &&
                    check.positive(at + "width_m", o.width_m);
    if (!ok) return false;
  }
  return true;
}

}  // namespace dtmpc
