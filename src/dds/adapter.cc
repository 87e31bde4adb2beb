#include "dtmpc/dds/adapter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "adapter_checks.h"
#include "idl_util.h"

namespace dtmpc::dds {

using internal::Check;
using internal::format;
using internal::header;
using internal::point;

InputSchema InputSchema::of(const Scenario& scenario) {
  InputSchema s;
  for (const RouteSpec& r : scenario.routes) s.route_ids.insert(r.id);
  for (const IntersectionSpec& x : scenario.intersections) s.intersection_ids.push_back(x.id);
  s.pinned_steps = scenario.config.ocp.pinned_steps;
  return s;
}

// ---- ego state ----

void encode(const EgoMeasurement& ego, const std::string& frame_id, msg::EgoState* out) {
  out->header = header(ego.time_s, frame_id);
  const std::vector<double>& x = ego.state;
  out->x_m = x.at(0);
  out->y_m = x.at(1);
  out->psi_rad = x.at(2);
  out->v_mps = x.at(3);
  out->has_yaw_dynamics = x.size() >= 6;
  out->v_y_mps = out->has_yaw_dynamics ? x[4] : 0.0;
  out->r_radps = out->has_yaw_dynamics ? x[5] : 0.0;
  std::copy(ego.covariance.begin(), ego.covariance.end(), out->covariance);
  assign(out->pinned_inputs, ego.pinned);
}

namespace {

const char* const kEgoFields[6] = {"x_m", "y_m", "psi_rad", "v_mps", "v_y_mps", "r_radps"};

/// A symmetric covariance with non-negative variances ("negative sigma" is rejected).
bool check_covariance(Check& c, const std::string& field, const std::array<double, 36>& m) {
  for (int i = 0; i < 36; ++i) {
    if (!c.finite(field + "[" + std::to_string(i) + "]", m[i])) return false;
  }
  for (int i = 0; i < 6; ++i) {
    const double var = m[i * 7];
    if (var < 0.0) {
      return c.fail(
          field + "[" + std::to_string(i * 7) + "]",
          std::string("(variance of ") + kEgoFields[i] + ") must be >= 0, got " + format(var));
    }
    for (int j = i + 1; j < 6; ++j) {
      const double a = m[i * 6 + j], b = m[j * 6 + i];
      if (std::abs(a - b) > 1e-9 * std::max({1.0, std::abs(a), std::abs(b)})) {
        return c.fail(field, "must be symmetric, got [" + std::to_string(i * 6 + j) +
                                 "] = " + format(a) + " and [" + std::to_string(j * 6 + i) +
                                 "] = " + format(b));
      }
    }
  }
  return true;
}

}  // namespace

bool decode(const msg::EgoState& in, const InputSchema& schema, EgoMeasurement* out,
            std::string* error) {
  Check c(error);
  if (!c.stamp("header.stamp", in.header.stamp)) return false;
  const double values[6] = {in.x_m, in.y_m, in.psi_rad, in.v_mps, in.v_y_mps, in.r_radps};
  const int n = in.has_yaw_dynamics ? 6 : 4;
  for (int i = 0; i < n; ++i) {
    if (!c.finite(kEgoFields[i], values[i])) return false;
  }
  EgoMeasurement m;
  std::copy(std::begin(in.covariance), std::end(in.covariance), m.covariance.begin());
  if (!check_covariance(c, "covariance", m.covariance)) return false;
  const auto pinned = view(in.pinned_inputs);
  const size_t want = static_cast<size_t>(schema.pinned_steps) * kMpccInputDim;
  if (!pinned.empty() && pinned.size() != want) {
    return c.fail("pinned_inputs",
                  "must be empty or hold k = " + std::to_string(schema.pinned_steps) + " rows of " +
                      std::to_string(kMpccInputDim) + " (" + std::to_string(want) +
                      " values), got " + std::to_string(pinned.size()));
  }
  if (!c.all_finite("pinned_inputs", in.pinned_inputs)) return false;
  m.time_s = from_stamp(in.header.stamp);
  m.state.assign(values, values + n);
  m.pinned = doubles(in.pinned_inputs);
  *out = std::move(m);
  return true;
}

bool decode(const msg::Odometry& in, EgoMeasurement* out, std::string* error) {
  Check c(error);
  if (!c.stamp("header.stamp", in.header.stamp)) return false;
  const auto& p = in.pose.pose.position;
  const auto& q = in.pose.pose.orientation;
  const auto& lin = in.twist.twist.linear;
  const auto& ang = in.twist.twist.angular;
  if (!c.finite("pose.pose.position.x", p.x) || !c.finite("pose.pose.position.y", p.y) ||
      !c.finite("pose.pose.orientation.x", q.x) || !c.finite("pose.pose.orientation.y", q.y) ||
      !c.finite("pose.pose.orientation.z", q.z) || !c.finite("pose.pose.orientation.w", q.w) ||
      !c.finite("twist.twist.linear.x", lin.x) || !c.finite("twist.twist.linear.y", lin.y) ||
      !c.finite("twist.twist.angular.z", ang.z)) {
    return false;
  }
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!(norm2 > 1e-12)) return c.fail("pose.pose.orientation", "must be a non-zero quaternion");
  // Finite components can still overflow the norm (1e200^2 = inf), and the yaw below would be NaN.
  if (!std::isfinite(norm2)) {
    return c.fail("pose.pose.orientation",
                  "must be a quaternion of finite norm, got squared norm " + format(norm2));
  }
  // Yaw of the (normalised) quaternion: rotation about z of the Z-Y-X Euler angles.
  const double yaw =
      std::atan2(2.0 * (q.w * q.z + q.x * q.y), norm2 - 2.0 * (q.y * q.y + q.z * q.z));
  EgoMeasurement m;
  m.time_s = from_stamp(in.header.stamp);
  m.state = {p.x, p.y, yaw, lin.x, lin.y, ang.z};
  // ROS covariances are over (x, y, z, rot x, rot y, rot z); ours over (x, y, psi, v, v_y, r).
  const int idx[3] = {0, 1, 5};
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      m.covariance[a * 6 + b] = in.pose.covariance[idx[a] * 6 + idx[b]];
      m.covariance[(a + 3) * 6 + b + 3] = in.twist.covariance[idx[a] * 6 + idx[b]];
    }
  }
  for (int a = 0; a < 3; ++a) {
    const int k = idx[a] * 7;
    if (in.pose.covariance[k] < 0.0) {
      return c.fail("pose.covariance[" + std::to_string(k) + "]",
                    "(a variance) must be >= 0, got " + format(in.pose.covariance[k]));
    }
    if (in.twist.covariance[k] < 0.0) {
      return c.fail("twist.covariance[" + std::to_string(k) + "]",
                    "(a variance) must be >= 0, got " + format(in.twist.covariance[k]));
    }
  }
  if (!check_covariance(c, "covariance (pose and twist)", m.covariance)) return false;
  *out = std::move(m);
  return true;
}

// ---- objects ----

void encode(const ObjectsMeasurement& objects, const std::string& frame_id, msg::ObjectList* out) {
  out->header = header(objects.time_s, frame_id);
  auto list = resize(out->objects, objects.objects.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const PerceivedObject& o = objects.objects[i];
    msg::Object& m = list[i];
    m.id = dup(o.id);
    m.group = dup(o.group);
    m.object_class = dtmpc_msgs_msg_dds__Object_Constants_CLASS_CAR;
    m.x_m = o.x_m;
    m.y_m = o.y_m;
    m.heading_rad = o.heading_rad;
    m.speed_mps = o.speed_mps;
    m.covariance_m2[0] = o.covariance(0, 0);
    m.covariance_m2[1] = o.covariance(0, 1);
    m.covariance_m2[2] = o.covariance(1, 0);
    m.covariance_m2[3] = o.covariance(1, 1);
    m.sigma_speed_mps = o.sigma_speed_mps;
    m.existence_probability = o.existence_probability;
    m.length_m = o.length_m;
    m.width_m = o.width_m;
    auto routes = resize(m.routes, 1);
    routes[0] = {dup(o.route), 1.0, o.s_on_route_m};
  }
}

bool decode(const msg::ObjectList& in, const InputSchema& schema, ObjectsMeasurement* out,
            std::string* error) {
  Check c(error);
  if (!c.stamp("header.stamp", in.header.stamp)) return false;
  const auto objects = view(in.objects);
  // First the objects as sent (the first route hypothesis each), checked like any perception so
  // that a message names the field of the sample.
  Perception as_sent;
  for (size_t i = 0; i < objects.size(); ++i) {
    const msg::Object& m = objects[i];
    const std::string at = "objects[" + std::to_string(i) + "].";
    if (m.object_class > dtmpc_msgs_msg_dds__Object_Constants_CLASS_PEDESTRIAN) {
      return c.fail(at + "object_class",
                    "must be a CLASS_* value (0..5), got " + std::to_string(m.object_class));
    }
    const auto routes = view(m.routes);
    if (routes.empty()) return c.fail(at + "routes", "must name at least one route");
    double total = 0.0;
    for (size_t r = 0; r < routes.size(); ++r) {
      const std::string rat = at + "routes[" + std::to_string(r) + "].";
      const std::string id = str(routes[r].route);
      if (schema.route_ids.count(id) == 0) {
        std::string known;
        for (const std::string& k : schema.route_ids) known += (known.empty() ? "" : ", ") + k;
        return c.fail(rat + "route", "'" + id + "' is not a known route (known: " + known + ")");
      }
      if (!c.probability(rat + "probability", routes[r].probability) ||
          !c.finite(rat + "s_on_route_m", routes[r].s_on_route_m)) {
        return false;
      }
      total += routes[r].probability;
    }
    if (total > 1.0 + 1e-9) {
      return c.fail(at + "routes", "probabilities must sum to at most 1, got " + format(total));
    }
    PerceivedObject o;
    o.id = str(m.id);
    o.group = str(m.group).empty() ? o.id : str(m.group);
    o.route = str(routes[0].route);
    o.x_m = m.x_m;
    o.y_m = m.y_m;
    o.heading_rad = m.heading_rad;
    o.speed_mps = m.speed_mps;
    o.s_on_route_m = routes[0].s_on_route_m;
    o.covariance << m.covariance_m2[0], m.covariance_m2[1], m.covariance_m2[2], m.covariance_m2[3];
    o.sigma_speed_mps = m.sigma_speed_mps;
    o.existence_probability = m.existence_probability;
    o.length_m = m.length_m;
    o.width_m = m.width_m;
    as_sent.objects.push_back(std::move(o));
  }
  std::string why;
  if (!as_sent.IsValid(&why)) {
    // Perception names the covariance "covariance"; the message field is covariance_m2.
    if (const size_t at = why.find(".covariance "); at != std::string::npos) {
      why.replace(at, 12, ".covariance_m2 ");
    }
    if (error != nullptr) *error = why;
    return false;
  }
  ObjectsMeasurement m;
  m.time_s = from_stamp(in.header.stamp);
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto routes = view(objects[i].routes);
    if (routes.size() == 1) {
      m.objects.push_back(as_sent.objects[i]);
      continue;
    }
    for (const auto& hyp : routes) {
      if (hyp.probability <= 0.0) continue;
      PerceivedObject o = as_sent.objects[i];
      o.id += "@" + str(hyp.route);
      o.group += "@" + str(hyp.route);
      o.route = str(hyp.route);
      o.s_on_route_m = hyp.s_on_route_m;
      o.existence_probability *= hyp.probability;
      m.objects.push_back(std::move(o));
    }
  }
  *out = std::move(m);
  return true;
}

// ---- visibility ----

void encode(const VisibilityMeasurement& v, const std::vector<std::string>& intersection_ids,
            const std::string& frame_id, msg::Visibility* out) {
  out->header = header(v.time_s, frame_id);
  out->ego_visible_m = v.ego_visible_m;
  assign(out->crossing_visible_m, v.crossing_visible_m);
  auto ids = resize(out->intersection_ids, intersection_ids.size());
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = dup(intersection_ids[i]);
}

bool decode(const msg::Visibility& in, const InputSchema& schema, VisibilityMeasurement* out,
            std::string* error) {
  Check c(error);
  if (!c.stamp("header.stamp", in.header.stamp)) return false;
  if (!c.non_negative("ego_visible_m", in.ego_visible_m)) return false;
  const auto crossing = view(in.crossing_visible_m);
  std::string expected;
  for (const std::string& id : schema.intersection_ids) {
    expected += (expected.empty() ? "" : ", ") + id;
  }
  if (crossing.size() != schema.intersection_ids.size()) {
    return c.fail("crossing_visible_m",
                  "must hold one distance per intersection of the scenario (" +
                      std::to_string(schema.intersection_ids.size()) +
                      (expected.empty() ? "" : ": " + expected) + "), got " +
                      std::to_string(crossing.size()));
  }
  for (size_t i = 0; i < crossing.size(); ++i) {
    if (!c.non_negative("crossing_visible_m[" + std::to_string(i) + "]", crossing[i])) {
      return false;
    }
  }
  const auto ids = view(in.intersection_ids);
  if (!ids.empty()) {
    for (size_t i = 0; i < ids.size(); ++i) {
      if (i >= schema.intersection_ids.size() || str(ids[i]) != schema.intersection_ids[i]) {
        return c.fail(
            "intersection_ids[" + std::to_string(i) + "]",
            "'" + str(ids[i]) + "' does not match the scenario's intersections (" + expected + ")");
      }
    }
    if (ids.size() != schema.intersection_ids.size()) {
      return c.fail("intersection_ids", "must list all " +
                                            std::to_string(schema.intersection_ids.size()) +
                                            " intersections or none");
    }
  }
  out->time_s = from_stamp(in.header.stamp);
  out->ego_visible_m = in.ego_visible_m;
  out->crossing_visible_m = doubles(in.crossing_visible_m);
  return true;
}

// ---- routes ----

void encode(const std::vector<RouteSpec>& routes, double time_s, const std::string& frame_id,
            msg::RouteArray* out) {
  out->header = header(time_s, frame_id);
  auto list = resize(out->routes, routes.size());
  for (size_t i = 0; i < routes.size(); ++i) {
    const RouteSpec& r = routes[i];
    list[i].id = dup(r.id);
    list[i].speed_limit_mps = r.speed_limit_mps;
    list[i].lane_half_width_m = r.lane_half_width_m;
    list[i].length_m = r.route->length();
    const auto& vertices = r.route->vertices();
    auto line = resize(list[i].centerline_m, vertices.size());
    for (size_t v = 0; v < vertices.size(); ++v) line[v] = point(vertices[v]);
  }
}

bool decode(const msg::RouteArray& in, std::vector<RouteSpec>* out, std::string* error) {
  Check c(error);
  std::vector<RouteSpec> routes;
  std::set<std::string> ids;
  const auto list = view(in.routes);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = "routes[" + std::to_string(i) + "].";
    RouteSpec r;
    r.id = str(list[i].id);
    if (r.id.empty()) return c.fail(at + "id", "must not be empty");
    if (!ids.insert(r.id).second) return c.fail(at + "id", "'" + r.id + "' is not unique");
    if (!c.positive(at + "speed_limit_mps", list[i].speed_limit_mps) ||
        !c.positive(at + "lane_half_width_m", list[i].lane_half_width_m)) {
      return false;
    }
    r.speed_limit_mps = list[i].speed_limit_mps;
    r.lane_half_width_m = list[i].lane_half_width_m;
    std::vector<Eigen::Vector2d> vertices;
    const auto line = view(list[i].centerline_m);
    for (size_t v = 0; v < line.size(); ++v) {
      const std::string vat = at + "centerline_m[" + std::to_string(v) + "]";
      if (!c.finite(vat + ".x", line[v].x) || !c.finite(vat + ".y", line[v].y)) return false;
      vertices.emplace_back(line[v].x, line[v].y);
    }
    try {
      r.route = std::make_shared<const Route>(std::move(vertices));
    } catch (const std::exception& e) {
      return c.fail(at + "centerline_m", std::string("is not a usable route: ") + e.what());
    }
    routes.push_back(std::move(r));
  }
  *out = std::move(routes);
  return true;
}

// ---- maneuver weights ----

bool decode(const msg::ManeuverWeights& in, std::map<std::string, double>* out,
            std::string* error) {
  Check c(error);
  std::map<std::string, double> w;
  double total = 0.0;
  const auto list = view(in.weights);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = "weights[" + std::to_string(i) + "].";
    const std::string name = str(list[i].name);
    if (name.empty()) return c.fail(at + "name", "must not be empty");
    if (!c.non_negative(at + "value", list[i].value)) return false;
    if (!w.emplace(name, list[i].value).second) {
      return c.fail(at + "name", "'" + name + "' is given twice");
    }
    total += list[i].value;
  }
  if (!w.empty() && !(total > 0.0)) return c.fail("weights", "must not all be zero");
  *out = std::move(w);
  return true;
}

}  // namespace dtmpc::dds
