// Scene objects <-> JSON (scene_json.h): the field visitors, the reader that
// checks and reads, and the writer.

#include "scene_json.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/route/route.h"
#include "dtmpc/scenario/limits.h"

#include "benchmark_json.h"
#include "strict_json.h"

namespace dtmpc::internal {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// "at most 64 <what> (limit: <reason>), got 65".
[[noreturn]] void fail_count(const std::string& file, const std::string& path,
                             const std::string& what, const limits::Limit& limit,
                             std::size_t count) {
  fail(file, path,
       "at most " + format_number(limit.value) + " " + what + " (limit: " + limit.reason +
           "), got " + std::to_string(count));
}

// The limit on the number of elements of a top-level list (limits.h), or
// nullptr.
const limits::Limit* list_limit(std::string_view key) {
  if (key == "routes") return &limits::kMaxRoutes;
  if (key == "agents") return &limits::kMaxAgents;
  if (key == "occluders") return &limits::kMaxOccluders;
  if (key == "intersections") return &limits::kMaxIntersections;
  return nullptr;
}

enum class Presence { kRequired, kOptional };
constexpr Presence kRequired = Presence::kRequired;
constexpr Presence kOptional = Presence::kOptional;

/// Checks of a string, a referenced route and a point list: "" when the value
/// is acceptable, else the reason.
using TextCheck = std::function<std::string(const std::string&)>;
using RouteCheck = std::function<std::string(const RouteSpec&)>;
using PointsCheck = std::function<std::string(const std::vector<Eigen::Vector2d>&)>;

/// The JSON names of an enumeration that selects an object's type, and the
/// reason given for a key that only other types take.
template <class K>
struct KindNames {
  std::vector<std::pair<std::string, K>> names;
  /// (key, the object's type, the keys that type takes, the types that take
  /// `key`) -> reason.
  std::string (*not_applicable)(const std::string& key, const std::string& type,
                                const std::vector<std::string>& type_keys,
                                const std::vector<std::string>& takers);

  const std::string& name_of(K kind) const {
    for (const auto& [name, k] : names) {
      if (k == kind) return name;
    }
    throw std::logic_error("KindNames: a value without a name");
  }
};

const KindNames<AgentBehavior::Kind> kBehaviorKinds = {
    {{"constant_speed", AgentBehavior::Kind::kConstantSpeed},
     {"static", AgentBehavior::Kind::kStatic},
     {"brake_at_time", AgentBehavior::Kind::kBrakeAtTime},
     {"brake_at_last_moment", AgentBehavior::Kind::kBrakeAtLastMoment},
     {"recorded_trajectory", AgentBehavior::Kind::kRecordedTrajectory}},
    [](const std::string& key, const std::string& type, const std::vector<std::string>& type_keys,
       const std::vector<std::string>&) {
      return json_quoted(key) + " does not apply to behavior " + json_quoted(type) +
             (type_keys.empty() ? " (it takes no parameters)"
                                : " (its keys: " + join(type_keys) + ")");
    }};

const KindNames<IntersectionSpec::Kind> kIntersectionKinds = {
    {{"yield", IntersectionSpec::Kind::kYield},
     {"right_of_way", IntersectionSpec::Kind::kRightOfWay}},
    [](const std::string&, const std::string&, const std::vector<std::string>&,
       const std::vector<std::string>& takers) {
      return "applies only to " + join(takers) + " intersections";
    }};

// ---------------------------------------------------------------------------
// Every field of the scene, in file order. `V` is SceneReader or SceneWriter;
// the objects are mutable when reading and const when writing. Checks are
// run by the reader only.

template <class V, class R>
void visit_route(V& v, R& r) {
  v.text("id", r.id, kRequired);
  v.number("speed_limit_mps", r.speed_limit_mps, kRequired, positive());
  v.number("lane_half_width_m", r.lane_half_width_m, kOptional, positive());
  v.geometry(r);
}

template <class V, class E>
void visit_ego(V& v, E& ego) {
  const RouteSpec* route = v.route("route", ego.route);
  v.along("s_m", ego.s_m, route);
  v.number("d_m", ego.d_m, kOptional, any_finite());
  v.number("speed_mps", ego.speed_mps, kRequired, non_negative());
  v.optional_number("heading_rad", ego.heading_rad, any_finite());
}

template <class V, class B>
void visit_behavior(V& v, B& b, const AgentSpec& agent, const RouteSpec* route) {
  using Kind = AgentBehavior::Kind;
  v.kind("type", b.kind, kBehaviorKinds);
  v.when(b.kind, Kind::kStatic, [&] {
    v.relation(agent.speed_mps == 0.0,
               "a static agent needs speed_mps 0, got " + format_number(agent.speed_mps));
    v.optional_number("heading_rad", b.heading_rad, any_finite());
  });
  v.when(b.kind, Kind::kRecordedTrajectory, [&] {
    v.document("trajectory", b.trajectory, read_recorded_trajectory, recorded_trajectory_to_json);
  });
  v.when(b.kind, Kind::kBrakeAtTime, [&] {
    v.number("time_s", b.time_s, kRequired, non_negative());
    v.number("decel_mps2", b.decel_mps2, kRequired, positive());
  });
  v.when(b.kind, Kind::kBrakeAtLastMoment, [&] {
    v.along("stop_s_m", b.stop_s_m, route, agent.s_m);
    v.number("decel_mps2", b.decel_mps2, kRequired, positive());
    v.optional_number("resume_after_ego_s_m", b.resume_after_ego_s_m, non_negative());
    v.number("resume_accel_mps2", b.resume_accel_mps2, kOptional, positive());
  });
}

template <class V, class A>
void visit_agent(V& v, A& a) {
  v.text("id", a.id, kRequired);
  const RouteSpec* route = v.route("route", a.route);
  // A recorded trajectory gives the initial position and speed (its first
  // state, projected on the route).
  const bool replays = v.replays_trajectory(a);
  if (replays) {
    v.derived({"s_m", "d_m", "speed_mps"},
              "is given by the recorded trajectory (its first state); remove it");
  } else {
    v.along("s_m", a.s_m, route);
    v.number("d_m", a.d_m, kOptional, any_finite());
    v.number("speed_mps", a.speed_mps, kRequired, non_negative());
  }
  v.number("length_m", a.length_m, kOptional, positive());
  v.number("width_m", a.width_m, kOptional, positive());
  v.object("behavior", kOptional, [&] { visit_behavior(v, a.behavior, a, route); });
  if (replays) {
    v.on_read(a, [&](auto& agent) {  // generic: not instantiated for the writer
      const RecordedState& first = agent.behavior.trajectory.front();
      const FrenetPoint f = route->route->cartesian_to_frenet(first.x_m, first.y_m);
      agent.s_m = f.s;
      agent.d_m = f.d;
      agent.speed_mps = first.speed_mps;
    });
  }
  v.boolean("real", a.real);
  v.number("existence_probability", a.existence_probability, kOptional, probability());
  v.optional_number("resolved_at_s", a.resolved_at_s, non_negative());
  v.text("group", a.group, kOptional);
}

template <class V, class O>
void visit_occluder(V& v, O& o) {
  v.text("id", o.id, kRequired);
  v.points("polygon", o.polygon, 3, [](const std::vector<Eigen::Vector2d>& polygon) {
    double twice_area = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& p = polygon[i];
      const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
      twice_area += p.x() * q.y() - q.x() * p.y();
    }
    return std::abs(twice_area) > 1e-9 ? std::string() : "polygon has zero area";
  });
}

template <class V, class X>
void visit_intersection(V& v, X& x, const EgoSpec& ego) {
  using Kind = IntersectionSpec::Kind;
  v.text("id", x.id, kRequired);
  v.kind("type", x.kind, kIntersectionKinds);
  const RouteSpec* crossing = v.route("crossing_route", x.crossing_route, [&](const RouteSpec& r) {
    return r.id == ego.route ? "must differ from the ego route " + json_quoted(r.id)
                             : std::string();
  });
  v.along("ego_merge_s_m", x.ego_merge_s_m, v.route_named(ego.route));
  v.along("crossing_merge_s_m", x.crossing_merge_s_m, crossing);
  v.when(x.kind, Kind::kRightOfWay, [&] {
    v.along("crossing_stop_s_m", x.crossing_stop_s_m, crossing, 0.0, [&](double stop) {
      return stop > x.crossing_merge_s_m
                 ? "the stop line must not lie beyond the merge point (crossing_merge_s_m " +
                       format_number(x.crossing_merge_s_m) + "), got " + format_number(stop)
                 : std::string();
    });
  });
  v.optional_number("crossing_speed_mps", x.crossing_speed_mps, positive());
}

template <class V, class S>
void visit_scene(V& v, S& s) {
  v.text("name", s.name, kRequired,
         [](const std::string& name) { return name.empty() ? "must not be empty" : ""; });
  v.text("description", s.description, kOptional);
  v.editor_hint("$schema");
  v.external("duration_s");  // config_layering.h
  v.list("routes", s.routes, kRequired, [&](auto& r) { visit_route(v, r); });
  v.object("ego", kRequired, [&] { visit_ego(v, s.ego); });
  v.list("agents", s.agents, kOptional, [&](auto& a) { visit_agent(v, a); });
  v.list("occluders", s.occluders, kOptional, [&](auto& o) { visit_occluder(v, o); });
  v.list("intersections", s.intersections, kOptional,
         [&](auto& x) { visit_intersection(v, x, s.ego); });
  v.optional_document("goal", s.goal, read_goal, goal_to_json);
  v.optional_document("commonroad", s.commonroad, read_commonroad_origin,
                      commonroad_origin_to_json);
  v.external("config");  // config_layering.h
}

// ---------------------------------------------------------------------------
// Reading.

// Each object is visited twice: once to collect its key set (so an unknown
// key is reported as such before any value is read) and which keys only some
// types take, once to read. References resolve against the routes read so
// far, so routes come first in visit_scene().
class SceneReader {
 public:
  SceneReader(const std::string& file, const Scenario& scenario)
      : file_(file), scenario_(scenario) {}

  template <class Body>
  void read_object(const json& j, const std::string& path, Body&& body) {
    stack_.emplace_back();
    stack_.back().j = &j;
    stack_.back().path = path;
    body();
    {
      Frame& f = stack_.back();
      f.reader = std::make_unique<ObjectReader>(j, file_, path, f.keys);
      f.collecting = false;
    }
    body();
    stack_.pop_back();
  }

  void text(const char* key, std::string& out, Presence presence, const TextCheck& check = {}) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    out = presence == kRequired ? r.required_string(key) : r.string(key, out);
    if (check) fail_unless(check(out), r.path(key));
  }

  void number(const char* key, double& out, Presence presence, const Check& check) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    out = presence == kRequired ? r.required_number(key, check) : r.number(key, out, check);
  }

  void optional_number(const char* key, std::optional<double>& out, const Check& check) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    if (const json* j = r.find_optional(key)) out = read_number(*j, file_, r.path(key), check);
  }

  void boolean(const char* key, bool& out) {
    if (collect(key)) return;
    out = reader().boolean(key, out);
  }

  /// The route whose id the member `key` names.
  const RouteSpec* route(const char* key, std::string& id, const RouteCheck& check = {}) {
    if (collect(key)) return nullptr;
    const ObjectReader& r = reader();
    id = r.required_string(key);
    for (const RouteSpec& route : scenario_.routes) {
      if (route.id != id) continue;
      if (check) fail_unless(check(route), r.path(key));
      return &route;
    }
    std::vector<std::string> ids;
    for (const RouteSpec& route : scenario_.routes) ids.push_back(route.id);
    fail(file_, r.path(key), "unknown route " + json_quoted(id) + " (routes: " + join(ids) + ")");
  }

  /// A route already read (e.g. the ego's).
  const RouteSpec* route_named(const std::string& id) const {
    return stack_.back().collecting ? nullptr : &scenario_.route(id);
  }

  /// A position along `route` within [lo, route length] [m].
  void along(const char* key, double& out, const RouteSpec* route, double lo = 0.0,
             const Check& check = {}) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    const double s = r.required_number(key, any_finite());
    const double length = route->route->length();
    if (s < lo || s > length) {
      fail(file_, r.path(key),
           "must lie within [" + format_number(lo) + ", " + format_number(length) + "] on route " +
               json_quoted(route->id) + ", got " + format_number(s));
    }
    if (check) fail_unless(check(s), r.path(key));
    out = s;
  }

  void points(const char* key, std::vector<Eigen::Vector2d>& out, std::size_t min_size,
              const PointsCheck& check = {}) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    out = read_points(r.require(key), file_, r.path(key), min_size);
    if (check) fail_unless(check(out), r.path(key));
  }

  /// A route's geometry: its vertices "points", or built from "start",
  /// "spacing_m" and "segments" (straights and arcs).
  void geometry(RouteSpec& spec) {
    if (stack_.back().collecting) {
      for (const char* key : {"points", "start", "spacing_m", "segments"}) collect(key);
      return;
    }
    const ObjectReader& r = reader();
    const bool has_points = r.find("points") != nullptr;
    const bool has_segments = r.find("start") != nullptr || r.find("segments") != nullptr;
    if (has_points == has_segments) {
      fail(file_, r.path(),
           has_points ? "give either \"points\" or \"start\" + \"segments\", not both"
                      : "needs \"points\" or \"start\" + \"segments\"");
    }
    std::vector<Eigen::Vector2d> vertices;
    std::string geometry_path;
    if (has_points) {
      if (r.find("spacing_m")) {
        fail(file_, r.path("spacing_m"), "applies only to \"start\" + \"segments\" routes");
      }
      geometry_path = r.path("points");
      vertices = read_points(r.require("points"), file_, geometry_path, 2);
    } else {
      geometry_path = r.path("segments");
      vertices = built_vertices(r);
    }
    if (vertices.size() > limits::kMaxRouteVertices.value) {
      fail_count(file_, geometry_path, "route vertices", limits::kMaxRouteVertices,
                 vertices.size());
    }
    try {
      spec.route = std::make_shared<const Route>(std::move(vertices));
    } catch (const std::invalid_argument& e) {
      fail(file_, geometry_path, e.what());
    }
    if (spec.route->length() > limits::kMaxRouteLengthM.value) {
      fail(file_, geometry_path,
           "the route must be at most " + format_number(limits::kMaxRouteLengthM.value) +
               " m long (limit: " + limits::kMaxRouteLengthM.reason + "), got " +
               format_number(spec.route->length()) + " m");
    }
  }

  /// The type of the object; a key that only other types take is an error.
  template <class K>
  void kind(const char* key, K& out, const KindNames<K>& kinds) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    std::vector<std::string> names;
    for (const auto& [name, k] : kinds.names) names.push_back(name);
    const std::string name = read_choice(r.require(key), file_, r.path(key), names);
    for (const auto& [n, k] : kinds.names) {
      if (n == name) out = k;
    }
    const Frame& f = stack_.back();
    const int type = static_cast<int>(out);
    for (const auto& [present, value] : f.j->items()) {
      const auto takers = f.kinds_of_key.find(present);
      if (takers == f.kinds_of_key.end()) continue;  // every type takes it
      if (std::find(takers->second.begin(), takers->second.end(), type) != takers->second.end()) {
        continue;
      }
      std::vector<std::string> taker_names;
      for (int k : takers->second) taker_names.push_back(kinds.name_of(static_cast<K>(k)));
      const auto own = f.keys_of_kind.find(type);
      fail(
          file_, r.path(present),
          kinds.not_applicable(
              present, name, own == f.keys_of_kind.end() ? std::vector<std::string>() : own->second,
              taker_names));
    }
  }

  /// Fields that only objects of type `k` have.
  template <class K, class Body>
  void when(K type, K k, Body&& body) {
    Frame& f = stack_.back();
    if (!f.collecting) {
      if (type == k) body();
      return;
    }
    const int saved = f.kind_scope;
    f.kind_scope = static_cast<int>(k);
    f.keys_of_kind[f.kind_scope];  // a type may take no keys
    body();
    stack_.back().kind_scope = saved;
  }

  template <class Body>
  void object(const char* key, Presence presence, Body&& body) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    const json* j = presence == kRequired ? &r.require(key) : r.find(key);
    if (j != nullptr) read_object(*j, r.path(key), body);
  }

  /// An array of objects with unique, non-empty ids.
  template <class T, class Body>
  void list(const char* key, std::vector<T>& out, Presence presence, Body&& body) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    const json* items = presence == kRequired ? &r.require(key) : r.find(key);
    if (items == nullptr) return;
    const std::string path = r.path(key);
    expect_array(*items, file_, path);
    if (presence == kRequired && items->empty()) fail(file_, path, "needs at least one element");
    if (const limits::Limit* limit = list_limit(key); limit && items->size() > limit->value) {
      fail_count(file_, path, key, *limit, items->size());
    }
    std::map<std::string, std::string> ids;
    for (std::size_t i = 0; i < items->size(); ++i) {
      const std::string element_path = pointer_child(path, i);
      out.emplace_back();
      read_object((*items)[i], element_path, [&] { body(out.back()); });
      check_unique(out.back().id, pointer_child(element_path, "id"), &ids);
      check_element(out, path);
    }
  }

  /// A relation between fields of the object; its path names the object.
  void relation(bool holds, const std::string& reason) {
    if (!stack_.back().collecting && !holds) fail(file_, stack_.back().path, reason);
  }

  /// A key for editors: accepted, only its type (string) is checked.
  void editor_hint(const char* key) {
    if (collect(key)) return;
    reader().string(key, "");
  }

  /// A key that the caller reads.
  void external(const char* key) { collect(key); }

  /// A member read by its own reader `read(j, file, path)`
  /// (benchmark_json.h).
  template <class T, class Read, class Write>
  void document(const char* key, T& out, Read read, Write) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    out = read(r.require(key), file_, r.path(key));
  }
  template <class T, class Read, class Write>
  void optional_document(const char* key, std::optional<T>& out, Read read, Write) {
    if (collect(key)) return;
    const ObjectReader& r = reader();
    if (const json* j = r.find(key)) out = read(*j, file_, r.path(key));
  }

  /// Whether the agent being read has behavior "recorded_trajectory" (false
  /// while collecting keys, so that its derived keys are known keys).
  bool replays_trajectory(const AgentSpec&) const {
    const Frame& f = stack_.back();
    if (f.collecting || !f.j->is_object()) return false;
    const auto b = f.j->find("behavior");
    if (b == f.j->end() || !b->is_object()) return false;
    const auto type = b->find("type");
    return type != b->end() && *type == "recorded_trajectory";
  }

  /// Keys whose values follow from other members: present is an error.
  void derived(std::initializer_list<const char*> keys, const std::string& reason) {
    for (const char* key : keys) {
      if (collect(key)) continue;
      if (reader().find(key)) fail(file_, reader().path(key), reason);
    }
  }

  /// Runs `body(object)` in the reading pass (values that follow from those
  /// read).
  template <class T, class Body>
  void on_read(T& object, Body&& body) {
    if (!stack_.back().collecting) body(object);
  }

 private:
  struct Frame {
    const json* j = nullptr;
    std::string path;
    bool collecting = true;
    std::vector<std::string> keys;
    int kind_scope = -1;                                   ///< collecting inside when(): the type
    std::map<std::string, std::vector<int>> kinds_of_key;  ///< keys only some types take
    std::map<int, std::vector<std::string>> keys_of_kind;  ///< in visit order
    std::unique_ptr<ObjectReader> reader;
  };

  bool collect(const char* key) {
    Frame& f = stack_.back();
    if (!f.collecting) return false;
    if (std::find(f.keys.begin(), f.keys.end(), key) == f.keys.end()) f.keys.emplace_back(key);
    if (f.kind_scope >= 0) {
      f.kinds_of_key[key].push_back(f.kind_scope);
      f.keys_of_kind[f.kind_scope].emplace_back(key);
    }
    return true;
  }

  const ObjectReader& reader() const { return *stack_.back().reader; }

  void fail_unless(const std::string& why, const std::string& path) const {
    if (!why.empty()) fail(file_, path, why);
  }

  void check_unique(const std::string& id, const std::string& path,
                    std::map<std::string, std::string>* seen) const {
    if (id.empty()) fail(file_, path, "must not be empty");
    const auto [it, inserted] = seen->emplace(id, path);
    if (!inserted) {
      fail(file_, path, "duplicate id " + json_quoted(id) + " (also " + it->second + ")");
    }
  }

  // Agents of one group are real or not together; at most
  // kMaxHypothesisGroups groups (an agent without a group is its own) of
  // uncertain agents (existence_probability < 1), the maneuver branches.
  void check_element(const std::vector<AgentSpec>& agents, const std::string& path) const {
    const AgentSpec& a = agents.back();
    if (a.existence_probability < 1.0) {
      std::vector<std::string> hypotheses;
      for (const AgentSpec& b : agents) {
        if (b.existence_probability >= 1.0) continue;
        const std::string h = b.group.empty() ? "agent " + b.id : "group " + b.group;
        if (std::find(hypotheses.begin(), hypotheses.end(), h) == hypotheses.end()) {
          hypotheses.push_back(h);
        }
      }
      if (hypotheses.size() > limits::kMaxHypothesisGroups.value) {
        fail_count(file_,
                   pointer_child(pointer_child(path, agents.size() - 1), "existence_probability"),
                   "hypothesis groups of uncertain agents (existence_probability < 1; an agent "
                   "without a group is its own)",
                   limits::kMaxHypothesisGroups, hypotheses.size());
      }
    }
    if (a.group.empty()) return;
    for (std::size_t i = 0; i + 1 < agents.size(); ++i) {
      if (agents[i].group != a.group) continue;
      if (agents[i].real != a.real) {
        fail(file_, pointer_child(pointer_child(path, agents.size() - 1), "real"),
             "agents of group " + json_quoted(a.group) + " are real or not together, but " +
                 pointer_child(path, i) + " has real " + (agents[i].real ? "true" : "false"));
      }
      return;
    }
  }
  // At most kMaxOccluderVertices vertices in all polygons together.
  void check_element(const std::vector<OccluderSpec>& occluders, const std::string& path) const {
    std::size_t vertices = 0;
    for (const OccluderSpec& o : occluders) vertices += o.polygon.size();
    if (vertices > limits::kMaxOccluderVertices.value) {
      fail_count(file_, pointer_child(pointer_child(path, occluders.size() - 1), "polygon"),
                 "occluder vertices in all polygons together", limits::kMaxOccluderVertices,
                 vertices);
    }
  }
  template <class T>
  void check_element(const std::vector<T>&, const std::string&) const {}

  std::vector<Eigen::Vector2d> built_vertices(const ObjectReader& r) const {
    const ObjectReader start(r.require("start"), file_, r.path("start"),
                             {"x_m", "y_m", "heading_deg"});
    const double spacing = r.number("spacing_m", 1.0, positive());
    RouteBuilder builder(start.required_number("x_m", any_finite()),
                         start.required_number("y_m", any_finite()),
                         start.required_number("heading_deg", any_finite()) * kDegToRad, spacing);
    const json& segments = r.require("segments");
    const std::string segments_path = r.path("segments");
    expect_array(segments, file_, segments_path);
    if (segments.empty()) fail(file_, segments_path, "needs at least one segment");
    // The builder makes a vertex every `spacing` metres: the limits are
    // checked on the way, before a huge segment could allocate its vertices.
    double length = 0.0, vertices = 1.0;
    const auto add = [&](double segment_m, double min_vertices, const std::string& at) {
      length += segment_m;
      vertices += std::max(min_vertices, std::ceil(segment_m / spacing - 1e-9));
      if (length > limits::kMaxRouteLengthM.value) {
        fail(file_, at,
             "the route must be at most " + format_number(limits::kMaxRouteLengthM.value) +
                 " m long (limit: " + limits::kMaxRouteLengthM.reason + "), got " +
                 format_number(length) + " m up to here");
      }
      if (vertices > limits::kMaxRouteVertices.value) {
        fail(file_, at,
             "at most " + format_number(limits::kMaxRouteVertices.value) +
                 " route vertices (limit: " + limits::kMaxRouteVertices.reason +
                 "), got more than that up to here at spacing_m " + format_number(spacing));
      }
    };
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const std::string seg_path = pointer_child(segments_path, i);
      const ObjectReader seg(segments[i], file_, seg_path, {"straight_m", "arc"});
      const bool straight = seg.find("straight_m") != nullptr;
      if (straight == (seg.find("arc") != nullptr)) {
        fail(file_, seg_path, "needs exactly one of \"straight_m\" and \"arc\"");
      }
      if (straight) {
        const double l = seg.required_number("straight_m", positive());
        add(l, 1.0, seg.path("straight_m"));
        builder.straight(l);
      } else {
        const ObjectReader arc(seg.require("arc"), file_, seg.path("arc"),
                               {"radius_m", "angle_deg"});
        const double radius = arc.required_number("radius_m", positive());
        const double angle = arc.required_number("angle_deg", [](double a) {
          return a != 0.0 ? std::string() : "must not be 0 (left turns > 0, right turns < 0)";
        });
        add(radius * std::abs(angle * kDegToRad), 2.0, seg.path("arc"));
        builder.arc(radius, angle * kDegToRad);
      }
    }
    return builder.vertices();
  }

  const std::string& file_;
  const Scenario& scenario_;
  std::vector<Frame> stack_;
};

// ---------------------------------------------------------------------------
// Writing.

json points_json(const std::vector<Eigen::Vector2d>& points) {
  json out = json::array();
  for (const Eigen::Vector2d& p : points) out.push_back(json::array({p.x(), p.y()}));
  return out;
}

class SceneWriter {
 public:
  explicit SceneWriter(json* root) : current_(root) {}

  void text(const char* key, const std::string& v, Presence, const TextCheck& = {}) { set(key, v); }
  void number(const char* key, const double& v, Presence, const Check&) { set(key, v); }
  void optional_number(const char* key, const std::optional<double>& v, const Check&) {
    if (v) set(key, *v);
  }
  void boolean(const char* key, const bool& v) { set(key, v); }
  const RouteSpec* route(const char* key, const std::string& id, const RouteCheck& = {}) {
    set(key, id);
    return nullptr;
  }
  const RouteSpec* route_named(const std::string&) const { return nullptr; }
  void along(const char* key, const double& v, const RouteSpec*, double = 0.0, const Check& = {}) {
    set(key, v);
  }
  void points(const char* key, const std::vector<Eigen::Vector2d>& v, std::size_t,
              const PointsCheck& = {}) {
    set(key, points_json(v));
  }
  void geometry(const RouteSpec& spec) {
    if (!spec.route) {
      throw std::invalid_argument("scenario_to_json: route '" + spec.id + "' is null");
    }
    set("points", points_json(spec.route->vertices()));
  }
  template <class K>
  void kind(const char* key, const K& v, const KindNames<K>& kinds) {
    set(key, kinds.name_of(v));
  }
  template <class K, class Body>
  void when(K type, K k, Body&& body) {
    if (type == k) body();
  }
  template <class Body>
  void object(const char* key, Presence, Body&& body) {
    json* outer = current_;
    current_ = &((*current_)[key] = json::object());
    body();
    current_ = outer;
  }
  template <class T, class Body>
  void list(const char* key, const std::vector<T>& items, Presence, Body&& body) {
    json* outer = current_;
    json& array = (*current_)[key] = json::array();
    for (const T& item : items) {
      array.push_back(json::object());
      current_ = &array.back();
      body(item);
    }
    current_ = outer;
  }
  void relation(bool, const std::string&) {}
  void editor_hint(const char*) {}
  void external(const char*) {}
  template <class T, class Read, class Write>
  void document(const char* key, const T& v, Read, Write write) {
    set(key, write(v));
  }
  template <class T, class Read, class Write>
  void optional_document(const char* key, const std::optional<T>& v, Read, Write write) {
    if (v) set(key, write(*v));
  }
  bool replays_trajectory(const AgentSpec& a) const {
    return a.behavior.kind == AgentBehavior::Kind::kRecordedTrajectory;
  }
  void derived(std::initializer_list<const char*>, const std::string&) {}
  template <class T, class Body>
  void on_read(const T&, Body&&) {}

 private:
  template <class T>
  void set(const char* key, T&& v) {
    (*current_)[key] = std::forward<T>(v);
  }

  json* current_;
};

}  // namespace

void read_scene(const json& doc, const std::string& file, Scenario* s) {
  SceneReader reader(file, *s);
  reader.read_object(doc, "", [&] { visit_scene(reader, *s); });
}

json scene_to_json(const Scenario& s) {
  json doc = json::object();
  SceneWriter writer(&doc);
  visit_scene(writer, s);
  return doc;
}

}  // namespace dtmpc::internal
