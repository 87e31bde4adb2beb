#include "dtmpc/planner/prediction.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dtmpc/uncertainty/projection.h"

namespace dtmpc {

ObjectPrediction predict_object(const PerceivedObject& object, const Scenario& scenario,
                                double ego_s_m, int num_steps, double sample_time_s,
                                double accel_mps2, double ego_speed_mps) {
  const RunConfig& cfg = scenario.config;
  const RouteSpec& own = scenario.route(object.route);
  const RouteSpec& ego = scenario.route(scenario.ego.route);
  ObjectPrediction p;
  p.id = object.id;
  p.length_m = object.length_m;
  p.width_m = object.width_m;
  p.existence_probability = object.existence_probability;
  p.stop = cfg.object_stop;
  p.stop.sigma_v_mps = object.sigma_speed_mps;
  const double sigma0_2 = 0.5 * (object.covariance(0, 0) + object.covariance(1, 1));
  // Lateral offset of the measured position from its route, kept constant.
  const FrenetPoint own_f =
      own.route->cartesian_to_frenet(object.x_m, object.y_m, object.s_on_route_m, 10.0);
  std::optional<double> hint;
  // A vehicle behind the ego in its lane now (sample 0) is a follower, never
  // a lead: where its prediction passes the ego's current position it is
  // closing in from behind, and behind those positions the ego would have to
  // stop in front of it. A vehicle outside the ego lane now that enters it
  // later (merging) is a follower as well when it enters behind where the ego
  // will be by then at its current speed; one that enters ahead of that is a
  // lead wherever it is predicted in the lane ahead of the ego.
  bool follower = false;
  bool entered = false;
  for (int i = 0; i <= num_steps; ++i) {
    const double t = i * sample_time_s;
    const double v0 = object.speed_mps;
    const double a = std::min(0.0, accel_mps2);
    const double t_stop = a < 0.0 ? v0 / -a : std::numeric_limits<double>::infinity();
    const double tt = std::min(t, t_stop);
    const double s_own = own_f.s + v0 * tt + 0.5 * a * tt * tt;
    const double speed = std::max(0.0, v0 + a * tt);
    ObjectPrediction::Sample smp;
    const Eigen::Vector2d pos = own.route->frenet_to_cartesian(s_own, own_f.d);
    smp.x_m = pos.x();
    smp.y_m = pos.y();
    smp.heading_rad = own.route->heading(s_own);
    smp.speed_mps = speed;
    const double growth = cfg.prediction.sigma_growth_mps * t;
    const double var_along = sigma0_2 + growth * growth;
    const double c = std::cos(smp.heading_rad), s = std::sin(smp.heading_rad);
    Eigen::Matrix2d rot;
    rot << c, -s, s, c;
    smp.covariance = rot * Eigen::Vector2d(var_along, sigma0_2).asDiagonal() * rot.transpose();
    const FrenetPoint f = ego.route->cartesian_to_frenet(smp.x_m, smp.y_m, hint, 15.0);
    hint = f.s;
    smp.s_m = f.s;
    smp.d_m = f.d;
    const double ego_heading = ego.route->heading(f.s);
    const double tc = std::cos(ego_heading), ts = std::sin(ego_heading);
    smp.variance_lon_m2 = projected_variance(tc, ts, smp.covariance);
    smp.variance_lat_m2 = projected_variance(-ts, tc, smp.covariance);
    const double alignment = std::cos(smp.heading_rad - ego_heading);
    smp.speed_along_mps = speed * alignment;
    const bool within_route = f.s >= -5.0 && f.s <= ego.route->length() + 5.0;
    smp.near_route = within_route && std::abs(f.d) <= cfg.prediction.near_route_m;
    const bool in_lane =
        smp.near_route && std::abs(f.d) <= ego.lane_half_width_m && alignment > 0.7;
    if (i == 0) {
      follower = in_lane && f.s <= ego_s_m;
      entered = in_lane;
    } else if (in_lane && !entered) {
      entered = true;
      follower = f.s <= ego_s_m + std::max(0.0, ego_speed_mps) * t;
    }
    smp.follow = !follower && in_lane && f.s > ego_s_m;
    p.samples.push_back(smp);
  }
  return p;
}

}  // namespace dtmpc
