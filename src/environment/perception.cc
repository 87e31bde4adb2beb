#include "dtmpc/environment/perception.h"

#include <set>

#include "dtmpc/environment/field_check.h"

namespace dtmpc {

bool Perception::IsValid(std::string* error) const {
  FieldCheck check(error);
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
