// Scene objects <-> JSON (scene_json.h): the reader of routes, ego, agents,
// occluders and intersections, and the writer.

#include "scene_json.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dtmpc/route/route.h"

#include "strict_json.h"

namespace dtmpc::internal {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

struct Reader {
  const std::string& file;

  // Unique ids within one list.
  void check_unique(const std::string& id, const std::string& path,
                    std::map<std::string, std::string>* seen) const {
    if (id.empty()) fail(file, path, "must not be empty");
    const auto [it, inserted] = seen->emplace(id, path);
    if (!inserted) {
      fail(file, path, "duplicate id " + json_quoted(id) + " (also " + it->second + ")");
    }
  }

  const RouteSpec& route_ref(const Scenario& s, const ObjectReader& r, const char* key) const {
    const std::string id = r.required_string(key);
    for (const RouteSpec& route : s.routes) {
      if (route.id == id) return route;
    }
    std::vector<std::string> ids;
    for (const RouteSpec& route : s.routes) ids.push_back(route.id);
    fail(file, r.path(key), "unknown route " + json_quoted(id) + " (routes: " + join(ids) + ")");
  }

  // A position along `route` within [lo, route length].
  double along(const ObjectReader& r, const char* key, const RouteSpec& route,
               double lo = 0.0) const {
    const double s = r.required_number(key, any_finite());
    const double length = route.route->length();
    if (s < lo || s > length) {
      fail(file, r.path(key),
           "must lie within [" + format_number(lo) + ", " + format_number(length) + "] on route " +
               json_quoted(route.id) + ", got " + format_number(s));
    }
    return s;
  }

  RouteSpec route(const json& j, const std::string& path) const {
    const ObjectReader r(
        j, file, path,
        {"id", "speed_limit_mps", "lane_half_width_m", "points", "start", "spacing_m", "segments"});
    RouteSpec spec;
    spec.id = r.required_string("id");
    spec.speed_limit_mps = r.required_number("speed_limit_mps", positive());
    spec.lane_half_width_m = r.number("lane_half_width_m", spec.lane_half_width_m, positive());
    const bool has_points = r.find("points") != nullptr;
    const bool has_segments = r.find("start") != nullptr || r.find("segments") != nullptr;
    if (has_points == has_segments) {
      fail(file, path,
           has_points ? "give either \"points\" or \"start\" + \"segments\", not both"
                      : "needs \"points\" or \"start\" + \"segments\"");
    }
    std::vector<Eigen::Vector2d> vertices;
    std::string geometry_path;
    if (has_points) {
      if (r.find("spacing_m")) {
        fail(file, r.path("spacing_m"), "applies only to \"start\" + \"segments\" routes");
      }
      geometry_path = r.path("points");
      vertices = read_points(r.require("points"), file, geometry_path, 2);
    } else {
      geometry_path = r.path("segments");
      vertices = built_vertices(r);
    }
    try {
      spec.route = std::make_shared<const Route>(std::move(vertices));
    } catch (const std::invalid_argument& e) {
      fail(file, geometry_path, e.what());
    }
    return spec;
  }

  std::vector<Eigen::Vector2d> built_vertices(const ObjectReader& r) const {
    const ObjectReader start(r.require("start"), file, r.path("start"),
                             {"x_m", "y_m", "heading_deg"});
    const double spacing = r.number("spacing_m", 1.0, positive());
    RouteBuilder builder(start.required_number("x_m", any_finite()),
                         start.required_number("y_m", any_finite()),
                         start.required_number("heading_deg", any_finite()) * kDegToRad, spacing);
    const json& segments = r.require("segments");
    const std::string segments_path = r.path("segments");
    expect_array(segments, file, segments_path);
    if (segments.empty()) fail(file, segments_path, "needs at least one segment");
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const std::string seg_path = pointer_child(segments_path, i);
      const ObjectReader seg(segments[i], file, seg_path, {"straight_m", "arc"});
      const bool straight = seg.find("straight_m") != nullptr;
      if (straight == (seg.find("arc") != nullptr)) {
        fail(file, seg_path, "needs exactly one of \"straight_m\" and \"arc\"");
      }
      if (straight) {
        builder.straight(seg.required_number("straight_m", positive()));
      } else {
        const ObjectReader arc(seg.require("arc"), file, seg.path("arc"),
                               {"radius_m", "angle_deg"});
        const double radius = arc.required_number("radius_m", positive());
        const double angle = arc.required_number("angle_deg", [](double a) {
          return a != 0.0 ? std::string() : "must not be 0 (left turns > 0, right turns < 0)";
        });
        builder.arc(radius, angle * kDegToRad);
      }
    }
    return builder.vertices();
  }

  EgoSpec ego(const json& j, const Scenario& s) const {
    const ObjectReader r(j, file, "/ego", {"route", "s_m", "d_m", "speed_mps"});
    EgoSpec ego;
    const RouteSpec& route = route_ref(s, r, "route");
    ego.route = route.id;
    ego.s_m = along(r, "s_m", route);
    ego.d_m = r.number("d_m", ego.d_m, any_finite());
    ego.speed_mps = r.required_number("speed_mps", non_negative());
    return ego;
  }

  AgentBehavior behavior(const json& j, const std::string& path, const AgentSpec& agent,
                         const RouteSpec& route) const {
    const ObjectReader r(
        j, file, path,
        {"type", "time_s", "decel_mps2", "stop_s_m", "resume_after_ego_s_m", "resume_accel_mps2"});
    struct Type {
      const char* name;
      AgentBehavior::Kind kind;
      std::vector<std::string> keys;
    };
    static const std::vector<Type> kTypes = {
        {"constant_speed", AgentBehavior::Kind::kConstantSpeed, {}},
        {"static", AgentBehavior::Kind::kStatic, {}},
        {"brake_at_time", AgentBehavior::Kind::kBrakeAtTime, {"time_s", "decel_mps2"}},
        {"brake_at_last_moment",
         AgentBehavior::Kind::kBrakeAtLastMoment,
         {"stop_s_m", "decel_mps2", "resume_after_ego_s_m", "resume_accel_mps2"}},
    };
    std::vector<std::string> names;
    for (const Type& t : kTypes) names.push_back(t.name);
    const std::string name = read_choice(r.require("type"), file, r.path("type"), names);
    const Type& type =
        *std::find_if(kTypes.begin(), kTypes.end(), [&](const Type& t) { return name == t.name; });
    for (const auto& [key, value] : j.items()) {
      if (key == "type" || key == kCommentKey) continue;
      if (std::find(type.keys.begin(), type.keys.end(), key) == type.keys.end()) {
        fail(file, r.path(key),
             json_quoted(key) + " does not apply to behavior " + json_quoted(name) +
                 (type.keys.empty() ? " (it takes no parameters)"
                                    : " (its keys: " + join(type.keys) + ")"));
      }
    }
    AgentBehavior b;
    b.kind = type.kind;
    switch (b.kind) {
      case AgentBehavior::Kind::kConstantSpeed:
        break;
      case AgentBehavior::Kind::kStatic:
        if (agent.speed_mps != 0.0) {
          fail(file, path,
               "a static agent needs speed_mps 0, got " + format_number(agent.speed_mps));
        }
        break;
      case AgentBehavior::Kind::kBrakeAtTime:
        b.time_s = r.required_number("time_s", non_negative());
        b.decel_mps2 = r.required_number("decel_mps2", positive());
        break;
      case AgentBehavior::Kind::kBrakeAtLastMoment:
        b.stop_s_m = along(r, "stop_s_m", route, agent.s_m);
        b.decel_mps2 = r.required_number("decel_mps2", positive());
        if (const json* resume = r.find_optional("resume_after_ego_s_m")) {
          b.resume_after_ego_s_m =
              read_number(*resume, file, r.path("resume_after_ego_s_m"), non_negative());
        }
        b.resume_accel_mps2 = r.number("resume_accel_mps2", b.resume_accel_mps2, positive());
        break;
    }
    return b;
  }

  AgentSpec agent(const json& j, const std::string& path, const Scenario& s) const {
    const ObjectReader r(j, file, path,
                         {"id", "route", "s_m", "d_m", "speed_mps", "length_m", "width_m",
                          "behavior", "real", "existence_probability", "resolved_at_s", "group"});
    AgentSpec a;
    a.id = r.required_string("id");
    const RouteSpec& route = route_ref(s, r, "route");
    a.route = route.id;
    a.s_m = along(r, "s_m", route);
    a.d_m = r.number("d_m", a.d_m, any_finite());
    a.speed_mps = r.required_number("speed_mps", non_negative());
    a.length_m = r.number("length_m", a.length_m, positive());
    a.width_m = r.number("width_m", a.width_m, positive());
    if (const json* b = r.find("behavior")) a.behavior = behavior(*b, r.path("behavior"), a, route);
    a.real = r.boolean("real", a.real);
    a.existence_probability =
        r.number("existence_probability", a.existence_probability, probability());
    if (const json* t = r.find_optional("resolved_at_s")) {
      a.resolved_at_s = read_number(*t, file, r.path("resolved_at_s"), non_negative());
    }
    a.group = r.string("group", a.group);
    return a;
  }

  OccluderSpec occluder(const json& j, const std::string& path) const {
    const ObjectReader r(j, file, path, {"id", "polygon"});
    OccluderSpec o;
    o.id = r.required_string("id");
    o.polygon = read_points(r.require("polygon"), file, r.path("polygon"), 3);
    double twice_area = 0.0;
    for (std::size_t i = 0; i < o.polygon.size(); ++i) {
      const Eigen::Vector2d& p = o.polygon[i];
      const Eigen::Vector2d& q = o.polygon[(i + 1) % o.polygon.size()];
      twice_area += p.x() * q.y() - q.x() * p.y();
    }
    if (!(std::abs(twice_area) > 1e-9)) fail(file, r.path("polygon"), "polygon has zero area");
    return o;
  }

  IntersectionSpec intersection(const json& j, const std::string& path, const Scenario& s) const {
    const ObjectReader r(j, file, path,
                         {"id", "type", "crossing_route", "ego_merge_s_m", "crossing_merge_s_m",
                          "crossing_stop_s_m", "crossing_speed_mps"});
    IntersectionSpec x;
    x.id = r.required_string("id");
    const std::string type =
        read_choice(r.require("type"), file, r.path("type"), {"yield", "right_of_way"});
    x.kind = type == "yield" ? IntersectionSpec::Kind::kYield : IntersectionSpec::Kind::kRightOfWay;
    const RouteSpec& crossing = route_ref(s, r, "crossing_route");
    if (crossing.id == s.ego.route) {
      fail(file, r.path("crossing_route"),
           "must differ from the ego route " + json_quoted(crossing.id));
    }
    x.crossing_route = crossing.id;
    x.ego_merge_s_m = along(r, "ego_merge_s_m", s.route(s.ego.route));
    x.crossing_merge_s_m = along(r, "crossing_merge_s_m", crossing);
    if (x.kind == IntersectionSpec::Kind::kRightOfWay) {
      const double stop = along(r, "crossing_stop_s_m", crossing);
      if (stop > x.crossing_merge_s_m) {
        fail(file, r.path("crossing_stop_s_m"),
             "the stop line must not lie beyond the merge point (crossing_merge_s_m " +
                 format_number(x.crossing_merge_s_m) + "), got " + format_number(stop));
      }
      x.crossing_stop_s_m = stop;
    } else if (r.find("crossing_stop_s_m")) {
      fail(file, r.path("crossing_stop_s_m"), "applies only to right_of_way intersections");
    }
    if (const json* v = r.find_optional("crossing_speed_mps")) {
      x.crossing_speed_mps = read_number(*v, file, r.path("crossing_speed_mps"), positive());
    }
    return x;
  }
};

// Iterates an array member (optional unless `required`), calling f(element, path).
template <class F>
void for_each_element(const ObjectReader& r, const char* key, bool required, F f) {
  const json* list = required ? &r.require(key) : r.find(key);
  if (list == nullptr) return;
  const std::string path = r.path(key);
  expect_array(*list, r.file(), path);
  if (required && list->empty()) fail(r.file(), path, "needs at least one element");
  for (std::size_t i = 0; i < list->size(); ++i) f((*list)[i], pointer_child(path, i));
}

json point_json(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

}  // namespace

void read_scene(const json& doc, const std::string& file, Scenario* scenario) {
  const ObjectReader top(doc, file, "",
                         {"$schema", "name", "description", "duration_s", "routes", "ego", "agents",
                          "occluders", "intersections", "config"});
  const Reader read{file};
  Scenario& s = *scenario;
  s.name = top.required_string("name");
  if (s.name.empty()) fail(file, "/name", "must not be empty");
  s.description = top.string("description", "");
  top.string("$schema", "");  // for editors; only its type is checked

  std::map<std::string, std::string> ids;
  for_each_element(top, "routes", true, [&](const json& j, const std::string& path) {
    s.routes.push_back(read.route(j, path));
    read.check_unique(s.routes.back().id, pointer_child(path, "id"), &ids);
  });
  s.ego = read.ego(top.require("ego"), s);
  ids.clear();
  std::map<std::string, std::pair<bool, std::string>> groups;  // group -> (real, first path)
  for_each_element(top, "agents", false, [&](const json& j, const std::string& path) {
    s.agents.push_back(read.agent(j, path, s));
    const AgentSpec& a = s.agents.back();
    read.check_unique(a.id, pointer_child(path, "id"), &ids);
    if (a.group.empty()) return;
    const auto [it, inserted] = groups.emplace(a.group, std::make_pair(a.real, path));
    if (!inserted && it->second.first != a.real) {
      fail(file, pointer_child(path, "real"),
           "agents of group " + json_quoted(a.group) + " are real or not together, but " +
               it->second.second + " has real " + (it->second.first ? "true" : "false"));
    }
  });
  ids.clear();
  for_each_element(top, "occluders", false, [&](const json& j, const std::string& path) {
    s.occluders.push_back(read.occluder(j, path));
    read.check_unique(s.occluders.back().id, pointer_child(path, "id"), &ids);
  });
  ids.clear();
  for_each_element(top, "intersections", false, [&](const json& j, const std::string& path) {
    s.intersections.push_back(read.intersection(j, path, s));
    read.check_unique(s.intersections.back().id, pointer_child(path, "id"), &ids);
  });
}

json scene_to_json(const Scenario& s) {
  json doc = json::object();
  doc["name"] = s.name;
  doc["description"] = s.description;
  doc["routes"] = json::array();
  for (const RouteSpec& r : s.routes) {
    if (!r.route) throw std::invalid_argument("scenario_to_json: route '" + r.id + "' is null");
    json points = json::array();
    for (const Eigen::Vector2d& p : r.route->vertices()) points.push_back(point_json(p));
    doc["routes"].push_back({{"id", r.id},
                             {"speed_limit_mps", r.speed_limit_mps},
                             {"lane_half_width_m", r.lane_half_width_m},
                             {"points", std::move(points)}});
  }
  doc["ego"] = {{"route", s.ego.route},
                {"s_m", s.ego.s_m},
                {"d_m", s.ego.d_m},
                {"speed_mps", s.ego.speed_mps}};
  doc["agents"] = json::array();
  for (const AgentSpec& a : s.agents) {
    const AgentBehavior& b = a.behavior;
    json behavior;
    switch (b.kind) {
      case AgentBehavior::Kind::kConstantSpeed:
        behavior = {{"type", "constant_speed"}};
        break;
      case AgentBehavior::Kind::kStatic:
        behavior = {{"type", "static"}};
        break;
      case AgentBehavior::Kind::kBrakeAtTime:
        behavior = {{"type", "brake_at_time"}, {"time_s", b.time_s}, {"decel_mps2", b.decel_mps2}};
        break;
      case AgentBehavior::Kind::kBrakeAtLastMoment:
        behavior = {{"type", "brake_at_last_moment"},
                    {"stop_s_m", b.stop_s_m},
                    {"decel_mps2", b.decel_mps2},
                    {"resume_accel_mps2", b.resume_accel_mps2}};
        if (b.resume_after_ego_s_m) behavior["resume_after_ego_s_m"] = *b.resume_after_ego_s_m;
        break;
    }
    json agent = {{"id", a.id},
                  {"route", a.route},
                  {"s_m", a.s_m},
                  {"d_m", a.d_m},
                  {"speed_mps", a.speed_mps},
                  {"length_m", a.length_m},
                  {"width_m", a.width_m},
                  {"behavior", std::move(behavior)},
                  {"real", a.real},
                  {"existence_probability", a.existence_probability},
                  {"group", a.group}};
    if (a.resolved_at_s) agent["resolved_at_s"] = *a.resolved_at_s;
    doc["agents"].push_back(std::move(agent));
  }
  doc["occluders"] = json::array();
  for (const OccluderSpec& o : s.occluders) {
    json polygon = json::array();
    for (const Eigen::Vector2d& p : o.polygon) polygon.push_back(point_json(p));
    doc["occluders"].push_back({{"id", o.id}, {"polygon", std::move(polygon)}});
  }
  doc["intersections"] = json::array();
  for (const IntersectionSpec& x : s.intersections) {
    const bool right_of_way = x.kind == IntersectionSpec::Kind::kRightOfWay;
    json j = {{"id", x.id},
              {"type", right_of_way ? "right_of_way" : "yield"},
              {"crossing_route", x.crossing_route},
              {"ego_merge_s_m", x.ego_merge_s_m},
              {"crossing_merge_s_m", x.crossing_merge_s_m}};
    if (right_of_way) j["crossing_stop_s_m"] = x.crossing_stop_s_m;
    if (x.crossing_speed_mps) j["crossing_speed_mps"] = *x.crossing_speed_mps;
    doc["intersections"].push_back(std::move(j));
  }
  return doc;
}

}  // namespace dtmpc::internal
