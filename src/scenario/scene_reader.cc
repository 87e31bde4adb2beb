// Reading a scene document (scene_json.h): SceneReader runs the field table
// of scene_fields.h over the document, checking keys, types, ranges and
// references, and builds route geometry from vertices or segments.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/io/strict_json.h"
#include "dtmpc/route/route.h"
#include "dtmpc/scenario/limits.h"

#include "scene_fields.h"
#include "scene_json.h"

namespace dtmpc::internal {
namespace {

using namespace scene_fields;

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

}  // namespace

void read_scene(const json& doc, const std::string& file, Scenario* s) {
  SceneReader reader(file, *s);
  reader.read_object(doc, "", [&] { scene_fields::visit_scene(reader, *s); });
}

}  // namespace dtmpc::internal
