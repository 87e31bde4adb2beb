#include "dtmpc/scenario/scenario_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "strict_json.h"

#ifndef DTMPC_SOURCE_SCENARIO_DIR
#error "DTMPC_SOURCE_SCENARIO_DIR must be defined (src/CMakeLists.txt)"
#endif

namespace dtmpc {

const RouteSpec& Scenario::route(const std::string& id) const {
  for (const RouteSpec& r : routes) {
    if (r.id == id) return r;
  }
  throw std::out_of_range("scenario '" + name + "' has no route '" + id + "'");
}

namespace {

namespace fs = std::filesystem;
using internal::fail;
using internal::json;
using internal::json_quoted;
using internal::ObjectReader;
using internal::pointer_child;

constexpr double kDegToRad = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------
// Configuration layering.

// Objects merge key by key; arrays and scalars (null included) replace.
void deep_merge(json& base, const json& patch) {
  if (!base.is_object() || !patch.is_object()) {
    base = patch;
    return;
  }
  for (const auto& [key, value] : patch.items()) {
    const auto it = base.find(key);
    if (it != base.end() && it->is_object() && value.is_object()) {
      deep_merge(*it, value);
    } else {
      base[key] = value;
    }
  }
}

std::vector<std::string> keys_of(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) {
    if (key != internal::kCommentKey) keys.push_back(key);
  }
  return keys;
}

struct AppliedOverride {
  std::string pointer;  // JSON pointer of the value it set
  std::string text;
};

AppliedOverride apply_override(json& config, const std::string& text, const std::string& file) {
  const std::string label = "override " + json_quoted(text) + ": ";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail(file, "/config", label + "expected dotted.path=value");
  }
  const std::string dotted = text.substr(0, eq);
  const std::string value_text = text.substr(eq + 1);

  json* node = &config;
  std::string pointer = "/config";
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(dotted.find('.', begin), dotted.size());
    const std::string part = dotted.substr(begin, end - begin);
    if (part.empty()) fail(file, pointer, label + "empty path component");
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) {
        std::vector<std::string> keys = keys_of(*node);
        std::sort(keys.begin(), keys.end());
        fail(file, pointer_child(pointer, part),
             label + "unknown key " + json_quoted(part) +
                 "; accepted keys: " + internal::join(keys));
      }
      node = &*it;
    } else if (node->is_array()) {
      const bool digits =
          std::all_of(part.begin(), part.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
      const std::size_t index = digits && part.size() < 10 ? std::stoul(part) : node->size();
      if (index >= node->size()) {
        fail(file, pointer_child(pointer, part),
             label + "no element " + json_quoted(part) + " in an array of " +
                 std::to_string(node->size()));
      }
      node = &(*node)[index];
    } else {
      fail(file, pointer,
           label + "cannot descend into " + std::string(node->type_name()) + " with " +
               json_quoted(part));
    }
    pointer = pointer_child(pointer, part);
    if (end == dotted.size()) break;
    begin = end + 1;
  }
  if (node->is_object()) {
    fail(file, pointer, label + "is an object; set its keys one by one (" + dotted + ".<key>=...)");
  }
  json value = json::parse(value_text, nullptr, /*allow_exceptions=*/false);
  *node = value.is_discarded() ? json(value_text) : std::move(value);
  return {pointer, text};
}

// The defaults file: {"config": {...}} setting every key.
void check_defaults(const json& defaults, const std::string& file) {
  internal::check_keys(defaults, file, "", {"$schema", "config"});
  const auto it = defaults.find("config");
  if (it == defaults.end()) fail(file, "", "missing required key \"config\"");
  config_from_json(*it, file, "/config");
  // Every key must be set: overrides can only change keys that exist.
  const auto check_complete = [&](const auto& self, const json& have, const json& want,
                                  const std::string& path) -> void {
    for (const auto& [key, value] : want.items()) {
      const auto found = have.find(key);
      if (found == have.end()) {
        fail(file, path, "missing key " + json_quoted(key) + " (the defaults must set every key)");
      }
      if (value.is_object()) self(self, *found, value, pointer_child(path, key));
    }
  };
  check_complete(check_complete, *it, config_to_json(RunConfig{}), "/config");
}

// ---------------------------------------------------------------------------
// Scene objects.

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
    fail(file, r.path(key),
         "unknown route " + json_quoted(id) + " (routes: " + internal::join(ids) + ")");
  }

  // A position along `route` within [lo, route length].
  double along(const ObjectReader& r, const char* key, const RouteSpec& route,
               double lo = 0.0) const {
    const double s = r.required_number(key, internal::any_finite());
    const double length = route.route->length();
    if (s < lo || s > length) {
      fail(file, r.path(key),
           "must lie within [" + internal::format_number(lo) + ", " +
               internal::format_number(length) + "] on route " + json_quoted(route.id) + ", got " +
               internal::format_number(s));
    }
    return s;
  }

  RouteSpec route(const json& j, const std::string& path) const {
    const ObjectReader r(
        j, file, path,
        {"id", "speed_limit_mps", "lane_half_width_m", "points", "start", "spacing_m", "segments"});
    RouteSpec spec;
    spec.id = r.required_string("id");
    spec.speed_limit_mps = r.required_number("speed_limit_mps", internal::positive());
    spec.lane_half_width_m =
        r.number("lane_half_width_m", spec.lane_half_width_m, internal::positive());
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
      vertices = internal::read_points(r.require("points"), file, geometry_path, 2);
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
    const double spacing = r.number("spacing_m", 1.0, internal::positive());
    RouteBuilder builder(start.required_number("x_m", internal::any_finite()),
                         start.required_number("y_m", internal::any_finite()),
                         start.required_number("heading_deg", internal::any_finite()) * kDegToRad,
                         spacing);
    const json& segments = r.require("segments");
    const std::string segments_path = r.path("segments");
    internal::expect_array(segments, file, segments_path);
    if (segments.empty()) fail(file, segments_path, "needs at least one segment");
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const std::string seg_path = pointer_child(segments_path, i);
      const ObjectReader seg(segments[i], file, seg_path, {"straight_m", "arc"});
      const bool straight = seg.find("straight_m") != nullptr;
      if (straight == (seg.find("arc") != nullptr)) {
        fail(file, seg_path, "needs exactly one of \"straight_m\" and \"arc\"");
      }
      if (straight) {
        builder.straight(seg.required_number("straight_m", internal::positive()));
      } else {
        const ObjectReader arc(seg.require("arc"), file, seg.path("arc"),
                               {"radius_m", "angle_deg"});
        const double radius = arc.required_number("radius_m", internal::positive());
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
    ego.d_m = r.number("d_m", ego.d_m, internal::any_finite());
    ego.speed_mps = r.required_number("speed_mps", internal::non_negative());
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
    const std::string name = internal::read_choice(r.require("type"), file, r.path("type"), names);
    const Type& type =
        *std::find_if(kTypes.begin(), kTypes.end(), [&](const Type& t) { return name == t.name; });
    for (const auto& [key, value] : j.items()) {
      if (key == "type" || key == internal::kCommentKey) continue;
      if (std::find(type.keys.begin(), type.keys.end(), key) == type.keys.end()) {
        fail(file, r.path(key),
             json_quoted(key) + " does not apply to behavior " + json_quoted(name) +
                 (type.keys.empty() ? " (it takes no parameters)"
                                    : " (its keys: " + internal::join(type.keys) + ")"));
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
               "a static agent needs speed_mps 0, got " + internal::format_number(agent.speed_mps));
        }
        break;
      case AgentBehavior::Kind::kBrakeAtTime:
        b.time_s = r.required_number("time_s", internal::non_negative());
        b.decel_mps2 = r.required_number("decel_mps2", internal::positive());
        break;
      case AgentBehavior::Kind::kBrakeAtLastMoment:
        b.stop_s_m = along(r, "stop_s_m", route, agent.s_m);
        b.decel_mps2 = r.required_number("decel_mps2", internal::positive());
        if (const json* resume = r.find_optional("resume_after_ego_s_m")) {
          b.resume_after_ego_s_m = internal::read_number(
              *resume, file, r.path("resume_after_ego_s_m"), internal::non_negative());
        }
        b.resume_accel_mps2 =
            r.number("resume_accel_mps2", b.resume_accel_mps2, internal::positive());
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
    a.d_m = r.number("d_m", a.d_m, internal::any_finite());
    a.speed_mps = r.required_number("speed_mps", internal::non_negative());
    a.length_m = r.number("length_m", a.length_m, internal::positive());
    a.width_m = r.number("width_m", a.width_m, internal::positive());
    if (const json* b = r.find("behavior")) a.behavior = behavior(*b, r.path("behavior"), a, route);
    a.real = r.boolean("real", a.real);
    a.existence_probability =
        r.number("existence_probability", a.existence_probability, internal::probability());
    if (const json* t = r.find_optional("resolved_at_s")) {
      a.resolved_at_s =
          internal::read_number(*t, file, r.path("resolved_at_s"), internal::non_negative());
    }
    a.group = r.string("group", a.group);
    return a;
  }

  OccluderSpec occluder(const json& j, const std::string& path) const {
    const ObjectReader r(j, file, path, {"id", "polygon"});
    OccluderSpec o;
    o.id = r.required_string("id");
    o.polygon = internal::read_points(r.require("polygon"), file, r.path("polygon"), 3);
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
        internal::read_choice(r.require("type"), file, r.path("type"), {"yield", "right_of_way"});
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
                 internal::format_number(x.crossing_merge_s_m) + "), got " +
                 internal::format_number(stop));
      }
      x.crossing_stop_s_m = stop;
    } else if (r.find("crossing_stop_s_m")) {
      fail(file, r.path("crossing_stop_s_m"), "applies only to right_of_way intersections");
    }
    if (const json* v = r.find_optional("crossing_speed_mps")) {
      x.crossing_speed_mps =
          internal::read_number(*v, file, r.path("crossing_speed_mps"), internal::positive());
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
  internal::expect_array(*list, r.file(), path);
  if (required && list->empty()) fail(r.file(), path, "needs at least one element");
  for (std::size_t i = 0; i < list->size(); ++i) f((*list)[i], pointer_child(path, i));
}

Scenario build_scenario(const json& doc, const json& defaults, const std::string& file,
                        const std::string& defaults_file,
                        const std::vector<std::string>& overrides) {
  check_defaults(defaults, defaults_file);
  const ObjectReader top(doc, file, "",
                         {"$schema", "name", "description", "duration_s", "routes", "ego", "agents",
                          "occluders", "intersections", "config"});
  const Reader read{file};
  Scenario s;
  s.source = file;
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

  // Configuration: defaults < scenario "config" < "duration_s" < overrides.
  json config = defaults.at("config");
  const json* scenario_config = top.find("config");
  if (scenario_config != nullptr) deep_merge(config, *scenario_config);
  if (const json* duration = top.find("duration_s")) {
    const double d = internal::read_number(*duration, file, "/duration_s", internal::positive());
    if (scenario_config && scenario_config->contains("loop") &&
        scenario_config->at("loop").contains("duration_s")) {
      fail(file, "/duration_s", "also set as /config/loop/duration_s; give it once");
    }
    if (config.contains("loop") && config["loop"].is_object()) config["loop"]["duration_s"] = d;
  }
  std::vector<AppliedOverride> applied;
  for (const std::string& o : overrides) applied.push_back(apply_override(config, o, file));
  try {
    s.config = config_from_json(config, file, "/config");
  } catch (const ScenarioError& e) {
    for (const AppliedOverride& o : applied) {
      if (e.path == o.pointer || e.path.starts_with(o.pointer + "/")) {
        throw ScenarioError(e.file, e.path,
                            e.reason + " (set by override " + json_quoted(o.text) + ")");
      }
    }
    throw;
  }
  return s;
}

json point_json(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

}  // namespace

Scenario scenario_from_json(const nlohmann::json& scenario, const nlohmann::json& defaults,
                            const std::string& file, const std::string& defaults_file) {
  return build_scenario(scenario, defaults, file, defaults_file, {});
}

nlohmann::json scenario_to_json(const Scenario& s) {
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
  doc["config"] = config_to_json(s.config);
  return doc;
}

std::string scenario_directory() {
  const char* env = std::getenv("DTMPC_SCENARIO_DIR");
  if (env != nullptr && *env != '\0') return env;
  return DTMPC_SOURCE_SCENARIO_DIR;
}

std::vector<std::string> list_scenarios(const std::string& directory) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) fail(directory, "", "not a directory");
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".json" || !entry.is_regular_file(ec)) continue;
    const std::string file = p.filename().string();
    if (file == "defaults.json" || file == "schema.json") continue;
    names.push_back(p.stem().string());
  }
  if (ec) fail(directory, "", "cannot list: " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

Scenario load_scenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const bool is_name = name_or_path.find('/') == std::string::npos &&
                       !name_or_path.ends_with(".json") && !name_or_path.empty();
  std::string file = name_or_path;
  if (is_name) {
    const std::string directory = scenario_directory();
    file = (fs::path(directory) / (name_or_path + ".json")).string();
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      std::string available;
      if (fs::is_directory(directory, ec)) available = internal::join(list_scenarios(directory));
      fail(file, "",
           "no scenario named " + json_quoted(name_or_path) + " in " + directory +
               " (available: " + (available.empty() ? "none" : available) + ")");
    }
  }
  const json doc = read_json_file(file);
  const fs::path parent = fs::path(file).parent_path();
  const std::string defaults_file =
      (parent.empty() ? fs::path("defaults.json") : parent / "defaults.json").string();
  std::error_code ec;
  if (!fs::exists(defaults_file, ec)) {
    fail(defaults_file, "",
         "no such file (the defaults next to the scenario " + file + " are required)");
  }
  const json defaults = read_json_file(defaults_file);
  return build_scenario(doc, defaults, file, defaults_file, overrides);
}

}  // namespace dtmpc
