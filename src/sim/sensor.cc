#include "dtmpc/sim/sensor.h"

#include <algorithm>
#include <cmath>

namespace dtmpc {

Sensor::Sensor(const Scenario& scenario, const SensorConfig& config)
    : scenario_(scenario), config_(config), rng_(config.seed) {}

Sensor::Sensor(const Scenario& scenario, const SensorConfig& config, const Sensor& previous)
    : scenario_(scenario), config_(config), rng_(config.seed) {
  if (config.seed == previous.config_.seed) {
    rng_ = previous.rng_;
    normal_ = previous.normal_;
  }
}

double Sensor::visible_distance(const Route& route, double s_start, int dir, double max_m,
                                const Eigen::Vector2d& eye, const World& world) const {
  const double step = config_.visibility_step_m;
  const double limit = max_m + 1e-9;
  // The samples d = i * step walk the mapped route only, so their number is
  // at most length / step whatever max_m (the sensor range) is: the straight
  // continuation past the route's end is not map, and no hidden road user
  // can come from there. A walk that reaches the end unobstructed and within
  // range therefore sees max_m.
  const double mapped = dir > 0 ? route.length() - s_start : s_start;
  if (!(mapped >= 0.0) || !std::isfinite(limit) || !(step > 0.0)) return 0.0;
  const double last = std::min(limit, mapped + 1e-9);
  const long long samples = static_cast<long long>(std::floor(last / step));
  double visible = 0.0;
  for (long long i = 1; i <= samples; ++i) {
    const double d = static_cast<double>(i) * step;
    const Eigen::Vector2d p = route.frenet_to_cartesian(s_start + dir * d, 0.0);
    if ((p - eye).norm() > config_.range_m || !line_of_sight(eye, p, world.occluders())) {
      return visible;
    }
    visible = d;
  }
  return limit > mapped ? max_m : visible;
}

Perception Sensor::sense(const World& world, const EgoTruth& ego, double ego_s_m) {
  Perception out;
  object_agents_.clear();
  out.time_s = world.time_s();
  out.ego_state = ego.state;
  out.ego_state[0] += config_.ego_sigma_position_m * normal_(rng_);
  out.ego_state[1] += config_.ego_sigma_position_m * normal_(rng_);
  out.ego_state[3] += config_.ego_sigma_speed_mps * normal_(rng_);
  const double psi = ego.state[2];
  const Eigen::Vector2d eye = ego.position() + 0.5 * scenario_.config.ocp.vehicle.length_m *
                                                   Eigen::Vector2d(std::cos(psi), std::sin(psi));

  const RouteSpec& ego_route = scenario_.route(scenario_.ego.route);
  const double horizon_m = config_.range_m + 1.0;
  out.ego_visible_m = visible_distance(*ego_route.route, ego_s_m, +1, horizon_m, eye, world);
  for (const IntersectionSpec& x : scenario_.intersections) {
    const Route& cross = *scenario_.route(x.crossing_route).route;
    out.crossing_visible_m.push_back(
        visible_distance(cross, x.crossing_merge_s_m, -1, horizon_m, eye, world));
  }

  for (int i = 0; i < world.num_agents(); ++i) {
    const AgentSpec& spec = world.spec(i);
    if (!world.agent(i).present) continue;  // a recorded trajectory not (yet / any more) running
    const bool resolved = spec.resolved_at_s && world.time_s() >= *spec.resolved_at_s - 1e-9;
    const double existence = resolved ? (spec.real ? 1.0 : 0.0) : spec.existence_probability;
    if (existence <= 0.0) continue;
    const OrientedBox box = world.agent_box(i);
    if ((box.centre - eye).norm() > config_.range_m) continue;
    bool seen = line_of_sight(eye, box.centre, world.occluders());
    for (const auto& c : box.corners()) seen = seen || line_of_sight(eye, c, world.occluders());
    if (!seen) continue;
    PerceivedObject o;
    o.id = spec.id;
    o.route = spec.route;
    o.group = spec.group.empty() ? spec.id : spec.group;
    o.x_m = box.centre.x() + config_.sigma_position_m * normal_(rng_);
    o.y_m = box.centre.y() + config_.sigma_position_m * normal_(rng_);
    o.heading_rad = box.heading_rad;
    o.speed_mps = std::max(0.0, world.agent(i).speed_mps + config_.sigma_speed_mps * normal_(rng_));
    o.s_on_route_m =
        world.agent_route(i).cartesian_to_frenet(o.x_m, o.y_m, world.agent(i).s_m, 10.0).s;
    o.covariance =
        Eigen::Matrix2d::Identity() * config_.sigma_position_m * config_.sigma_position_m;
    o.sigma_speed_mps = config_.sigma_speed_mps;
    o.existence_probability = existence;
    o.length_m = spec.length_m;
    o.width_m = spec.width_m;
    out.objects.push_back(o);
    object_agents_.push_back(i);
  }
  return out;
}

}  // namespace dtmpc
