#include "dtmpc/dds/adapter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/uncertainty/quantile.h"

#include "idl_util.h"

namespace dtmpc::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string format(double v) {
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

std_msgs_msg_dds__Header_ header(double t_s, const std::string& frame_id) {
  return {to_stamp(t_s), dup(frame_id)};
}

geometry_msgs_msg_dds__Point_ point(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

void assign_named(dds_sequence_dtmpc_msgs_msg_dds__NamedValue_& seq,
                  const std::vector<std::pair<std::string, double>>& values) {
  auto out = resize(seq, values.size());
  for (size_t i = 0; i < values.size(); ++i) out[i] = {dup(values[i].first), values[i].second};
}

/// NaN for an unset optional (the log's null), and back.
double or_nan(const std::optional<double>& v) { return v ? *v : kNaN; }
std::optional<double> unless_nan(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

const char* state_layout(int nx) { return nx == 7 ? "x,y,psi,v,v_y,r,s" : "x,y,psi,v,s"; }

bool parse_status(const std::string& name, SolveStatus* out) {
  for (int s = 0; s <= static_cast<int>(SolveStatus::kNotRun); ++s) {
    if (to_string(static_cast<SolveStatus>(s)) == name) {
      *out = static_cast<SolveStatus>(s);
      return true;
    }
  }
  return false;
}

/// The verdict of the run log (the shared evaluator's judgement): ok when accepted and within
/// the constraint tolerance, with a one-line label.
struct Verdict {
  bool ok = false;
  bool within = false;
  std::string label;
};
Verdict judge(const PlannerStep& p, double tolerance) {
  const double violation = p.evaluation.max_violation_overall();
  Verdict v;
  v.within = violation <= tolerance;
  v.ok = p.solved && v.within;
  v.label = "ok";
  if (!p.solved) {
    v.label = "rejected: " + (p.note.empty() ? std::string(to_string(p.summary.status)) : p.note);
  } else if (!v.within) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "violation %.1e above the tolerance %.1e", violation, tolerance);
    v.label = buf;
  }
  return v;
}

}  // namespace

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

// ---- the plan ----

void encode(const PlannerStep& p, int index, int nx, const RunConfig& config,
            const std::string& frame_id, msg::Plan* out) {
  out->header = header(p.time_s, frame_id);
  out->index = index;
  out->t_s = p.time_s;
  out->accepted = p.solved;
  out->note = dup(p.note);
  assign(out->ego_measured, p.x0);
  assign(out->pinned_inputs, p.pinned);
  out->shared_until_index = p.plan.layout.safety_end();
  out->pinned_steps = p.plan.layout.pinned_steps;
  out->state_layout = dup(state_layout(nx));
  out->input_layout = dup("delta,a,s_dot");
  auto branches = resize(out->branches, p.plan.num_branches());
  for (int m = 0; m < p.plan.num_branches(); ++m) {
    branches[m].maneuver = dup(p.plan.maneuver_names[m]);
    branches[m].weight = p.plan.weights[m];
    assign(branches[m].states, p.plan.branches[m].states);
    assign(branches[m].inputs, p.plan.branches[m].inputs);
  }
  const ZPlan& z = p.z_plan;
  out->z_plan.start_index = z.start_index;
  out->z_plan.start_s_m = z.start_s_m;
  out->z_plan.start_speed_mps = z.start_speed_mps;
  out->z_plan.stop_s_m = z.stop_s_m;
  out->z_plan.stop_sigma_m = z.stop_sigma_m;
  auto zpath = resize(out->z_plan.path, z.path.size());
  for (size_t i = 0; i < z.path.size(); ++i) zpath[i] = point(z.path[i]);
  std::vector<std::pair<std::string, double>> weights;
  for (const ManeuverBranch& b : p.scene.maneuvers) weights.emplace_back(b.name, b.weight);
  assign_named(out->weights, weights);
  out->decision = dup(p.decision.summary);
  size_t chance = 0;
  std::map<int, double> crc;  // g_crc per support point: the smallest normalised distance D
  for (const SafetyRow& r : p.evaluation.safety_rows) {
    if (r.family == ConstraintFamily::kChance) ++chance;
    if (r.family != ConstraintFamily::kCollision) continue;
    auto [it, inserted] = crc.emplace(r.stage, 1.0 - r.value);
    if (!inserted) it->second = std::min(it->second, 1.0 - r.value);
  }
  auto margins = resize(out->chance_margins, chance);
  size_t ci = 0;
  for (const SafetyRow& r : p.evaluation.safety_rows) {
    if (r.family == ConstraintFamily::kChance) margins[ci++] = {dup(r.label), r.stage, -r.value};
  }
  auto dist = resize(out->collision_distance, crc.size());
  size_t di = 0;
  for (const auto& [stage, d] : crc) dist[di++] = {stage, d};
  std::vector<std::pair<std::string, double>> viol;
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    viol.emplace_back(std::string(to_string(static_cast<ConstraintFamily>(f))),
                      p.evaluation.max_violation[f]);
  }
  assign_named(out->max_violation_by_family, viol);
  out->min_chance_margin_m = p.evaluation.min_chance_margin_m;
  out->z_plan_margin_m = p.evaluation.z_plan_margin_m;
  out->min_clearance_m = p.min_clearance_m;
  out->visible_until_s_m = or_nan(p.scene.visible_until_s);
  out->yield_stop_s_m = or_nan(p.scene.yield_stop_s);
  const SolveSummary& s = p.summary;
  auto& os = out->solver;
  os.name = dup(s.solver);
  os.status = dup(to_string(s.status));
  os.raw_status = dup(s.raw_status_name);
  os.message = dup(s.message);
  os.iterations = s.iterations;
  os.solve_ms = s.wall_time_s * 1e3;
  os.setup_ms = p.setup_ms;
  os.derivative_ms = s.derivative_time_s * 1e3;
  os.function_ms = s.function_time_s * 1e3;
  os.kkt_factorizations = s.kkt_factorizations;
  os.kkt_solves = s.kkt_solves;
  os.linear_solver_ms = s.linear_solver_time_s < 0.0 ? kNaN : s.linear_solver_time_s * 1e3;
  os.variables = s.num_variables;
  os.constraints = s.num_constraints;
  os.objective = s.objective;
  os.max_violation = p.evaluation.max_violation_overall();
  out->t_pin_s = p.time_budget_s;
  const double tolerance = config.solver.constraint_tolerance;
  const Verdict v = judge(p, tolerance);
  out->verdict.ok = v.ok;
  out->verdict.label = dup(v.label);
  out->verdict.total_cost = p.evaluation.total_cost;
  std::vector<std::pair<std::string, double>> cost;
  for (int f = 0; f < kNumCostFamilies; ++f) {
    cost.emplace_back(std::string(to_string(static_cast<CostFamily>(f))),
                      p.evaluation.cost_by_family[f]);
  }
  assign_named(out->verdict.cost_by_family, cost);
  out->verdict.max_violation = p.evaluation.max_violation_overall();
  out->verdict.tolerance = tolerance;
  out->verdict.within_tolerance = v.within;
  out->verdict.min_collision_distance = p.evaluation.min_collision_distance;
  const double quantile = chance_quantile(config.ocp.risk_alpha);
  auto preds = resize(out->predictions, p.scene.objects.size());
  for (size_t i = 0; i < preds.size(); ++i) {
    const ObjectPrediction& ob = p.scene.objects[i];
    auto& m = preds[i];
    m.id = dup(ob.id);
    m.existence_probability = ob.existence_probability;
    m.length_m = ob.length_m;
    m.width_m = ob.width_m;
    const size_t n = ob.samples.size();
    auto x = resize(m.x_m, n), y = resize(m.y_m, n), h = resize(m.heading_rad, n),
         v = resize(m.speed_mps, n), cov = resize(m.covariance_m2, 3 * n), s = resize(m.s_m, n),
         d = resize(m.d_m, n), lon = resize(m.sigma_lon_m, n), lat = resize(m.sigma_lat_m, n),
         along = resize(m.speed_along_mps, n), ell = resize(m.ellipse_m, 2 * n);
    auto near = resize(m.near_route, n), follow = resize(m.follow, n);
    for (size_t j = 0; j < n; ++j) {
      const ObjectPrediction::Sample& smp = ob.samples[j];
      x[j] = smp.x_m;
      y[j] = smp.y_m;
      h[j] = smp.heading_rad;
      v[j] = smp.speed_mps;
      cov[3 * j] = smp.covariance(0, 0);
      cov[3 * j + 1] = smp.covariance(0, 1);
      cov[3 * j + 2] = smp.covariance(1, 1);
      s[j] = smp.s_m;
      d[j] = smp.d_m;
      lon[j] = std::sqrt(std::max(0.0, smp.variance_lon_m2));
      lat[j] = std::sqrt(std::max(0.0, smp.variance_lat_m2));
      along[j] = smp.speed_along_mps;
      near[j] = smp.near_route;
      follow[j] = smp.follow;
      const EllipseObstacle e = occupancy_ellipse(ob, smp, quantile);
      ell[2 * j] = e.semi_major_m;
      ell[2 * j + 1] = e.semi_minor_m;
    }
  }
}

bool decode(const msg::Plan& in, const RunConfig& config, PlannerStep* out, int* index,
            std::string* error) {
  Check c(error);
  const int N = config.ocp.num_steps;
  const int k = config.ocp.pinned_steps;
  const int nx = mpcc_state_dim(config.loop.planner_model);
  const int nu = kMpccInputDim;
  if (!c.finite("t_s", in.t_s)) return false;
  if (str(in.state_layout) != state_layout(nx)) {
    return c.fail("state_layout", "'" + str(in.state_layout) + "' is not the planner model's '" +
                                      state_layout(nx) + "'");
  }
  if (in.pinned_steps != k || in.shared_until_index != 2 * k) {
    return c.fail("pinned_steps", "must be k = " + std::to_string(k) +
                                      " with shared_until_index 2k, got " +
                                      std::to_string(in.pinned_steps) + " and " +
                                      std::to_string(in.shared_until_index));
  }
  PlannerStep p;
  p.time_s = in.t_s;
  p.solved = in.accepted;
  p.note = str(in.note);
  p.x0 = doubles(in.ego_measured);
  p.pinned = doubles(in.pinned_inputs);
  if (p.x0.size() != static_cast<size_t>(nx) && (in.accepted || !p.x0.empty())) {
    return c.fail("ego_measured", "must hold nx = " + std::to_string(nx) + " values, got " +
                                      std::to_string(p.x0.size()));
  }
  if (p.pinned.size() != static_cast<size_t>(k * nu) && (in.accepted || !p.pinned.empty())) {
    return c.fail("pinned_inputs", "must hold k * 3 = " + std::to_string(k * nu) + " values, got " +
                                       std::to_string(p.pinned.size()));
  }
  const auto branches = view(in.branches);
  if (in.accepted && branches.empty()) return c.fail("branches", "must not be empty");
  p.plan.layout = HorizonLayout{N, k, static_cast<int>(branches.size())};
  p.plan.sample_time_s = config.ocp.sample_time_s;
  for (size_t m = 0; m < branches.size(); ++m) {
    const std::string at = "branches[" + std::to_string(m) + "].";
    BranchTrajectory b(N, nx, nu);
    const auto states = view(branches[m].states);
    const auto inputs = view(branches[m].inputs);
    if (states.size() != b.states.size() || inputs.size() != b.inputs.size()) {
      return c.fail(at + "states", "and inputs must hold (N + 1) * " + std::to_string(nx) + " = " +
                                       std::to_string(b.states.size()) +
                                       " and N * 3 = " + std::to_string(b.inputs.size()) +
                                       " values, got " + std::to_string(states.size()) + " and " +
                                       std::to_string(inputs.size()));
    }
    if (in.accepted && (!c.all_finite(at + "states", branches[m].states) ||
                        !c.all_finite(at + "inputs", branches[m].inputs))) {
      return false;
    }
    b.states.assign(states.begin(), states.end());
    b.inputs.assign(inputs.begin(), inputs.end());
    p.plan.branches.push_back(std::move(b));
    p.plan.maneuver_names.push_back(str(branches[m].maneuver));
    p.plan.weights.push_back(branches[m].weight);
  }
  const auto& z = in.z_plan;
  p.z_plan.start_index = z.start_index;
  p.z_plan.start_s_m = z.start_s_m;
  p.z_plan.start_speed_mps = z.start_speed_mps;
  p.z_plan.stop_s_m = z.stop_s_m;
  p.z_plan.stop_sigma_m = z.stop_sigma_m;
  for (const auto& q : view(z.path)) p.z_plan.path.emplace_back(q.x, q.y);
  for (const auto& w : view(in.weights)) {
    ManeuverBranch b;
    b.name = str(w.name);
    b.weight = w.value;
    p.scene.maneuvers.push_back(std::move(b));
  }
  p.decision.summary = str(in.decision);
  for (const auto& r : view(in.chance_margins)) {
    p.evaluation.safety_rows.push_back(
        {ConstraintFamily::kChance, str(r.constraint), r.index, -r.margin_m});
  }
  for (const auto& r : view(in.collision_distance)) {
    p.evaluation.safety_rows.push_back(
        {ConstraintFamily::kCollision, "collision", r.index, 1.0 - r.min_distance});
  }
  for (const auto& v : view(in.max_violation_by_family)) {
    for (int f = 0; f < kNumConstraintFamilies; ++f) {
      if (to_string(static_cast<ConstraintFamily>(f)) == str(v.name)) {
        p.evaluation.max_violation[f] = v.value;
      }
    }
  }
  p.evaluation.min_chance_margin_m = in.min_chance_margin_m;
  p.evaluation.z_plan_margin_m = in.z_plan_margin_m;
  p.min_clearance_m = in.min_clearance_m;
  p.scene.visible_until_s = unless_nan(in.visible_until_s_m);
  p.scene.yield_stop_s = unless_nan(in.yield_stop_s_m);
  const auto& s = in.solver;
  SolveSummary& ps = p.summary;
  ps.solver = str(s.name);
  if (!parse_status(str(s.status), &ps.status)) {
    return c.fail("solver.status", "'" + str(s.status) + "' is not a solve status");
  }
  ps.raw_status_name = str(s.raw_status);
  ps.message = str(s.message);
  ps.iterations = s.iterations;
  ps.wall_time_s = s.solve_ms * 1e-3;
  p.setup_ms = s.setup_ms;
  ps.derivative_time_s = s.derivative_ms * 1e-3;
  ps.function_time_s = s.function_ms * 1e-3;
  ps.kkt_factorizations = s.kkt_factorizations;
  ps.kkt_solves = s.kkt_solves;
  ps.linear_solver_time_s = std::isnan(s.linear_solver_ms) ? -1.0 : s.linear_solver_ms * 1e-3;
  ps.num_variables = s.variables;
  ps.num_constraints = s.constraints;
  ps.objective = s.objective;
  p.time_budget_s = in.t_pin_s;
  p.evaluation.total_cost = in.verdict.total_cost;
  for (const auto& v : view(in.verdict.cost_by_family)) {
    for (int f = 0; f < kNumCostFamilies; ++f) {
      if (to_string(static_cast<CostFamily>(f)) == str(v.name)) {
        p.evaluation.cost_by_family[f] = v.value;
      }
    }
  }
  p.evaluation.min_collision_distance = in.verdict.min_collision_distance;
  const auto preds = view(in.predictions);
  for (size_t i = 0; i < preds.size(); ++i) {
    const auto& m = preds[i];
    ObjectPrediction ob;
    ob.id = str(m.id);
    ob.existence_probability = m.existence_probability;
    ob.length_m = m.length_m;
    ob.width_m = m.width_m;
    const size_t n = m.x_m._length;
    const bool consistent = m.y_m._length == n && m.heading_rad._length == n &&
                            m.speed_mps._length == n && m.covariance_m2._length == 3 * n &&
                            m.s_m._length == n && m.d_m._length == n &&
                            m.sigma_lon_m._length == n && m.sigma_lat_m._length == n &&
                            m.speed_along_mps._length == n && m.near_route._length == n &&
                            m.follow._length == n && m.ellipse_m._length == 2 * n;
    if (!consistent) {
      return c.fail("predictions[" + std::to_string(i) + "]",
                    "columns must hold one entry per support point (" + std::to_string(n) +
                        "; covariance_m2 three, ellipse_m two)");
    }
    for (size_t j = 0; j < n; ++j) {
      ObjectPrediction::Sample smp;
      smp.x_m = m.x_m._buffer[j];
      smp.y_m = m.y_m._buffer[j];
      smp.heading_rad = m.heading_rad._buffer[j];
      smp.speed_mps = m.speed_mps._buffer[j];
      const double* cv = m.covariance_m2._buffer + 3 * j;
      smp.covariance << cv[0], cv[1], cv[1], cv[2];
      smp.s_m = m.s_m._buffer[j];
      smp.d_m = m.d_m._buffer[j];
      smp.variance_lon_m2 = m.sigma_lon_m._buffer[j] * m.sigma_lon_m._buffer[j];
      smp.variance_lat_m2 = m.sigma_lat_m._buffer[j] * m.sigma_lat_m._buffer[j];
      smp.speed_along_mps = m.speed_along_mps._buffer[j];
      smp.near_route = m.near_route._buffer[j];
      smp.follow = m.follow._buffer[j];
      ob.samples.push_back(smp);
    }
    p.scene.objects.push_back(std::move(ob));
  }
  *out = std::move(p);
  if (index != nullptr) *index = in.index;
  return true;
}

}  // namespace dtmpc::dds
