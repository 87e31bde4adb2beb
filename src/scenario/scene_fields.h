#pragma once
// The field table of a scene document (scene_json.h): one visitor per scene
// object lists every field once, in file order -- its JSON key, whether it is
// required, its range check and the references it makes. Both directions
// instantiate the same visitors: SceneReader (scene_reader.cc) checks and
// reads, SceneWriter (scene_writer.cc) writes, so a field cannot be read under
// one name and written under another, or written and then not read.
//
// A visitor V provides text, number, optional_number, boolean, route,
// route_named, along, points, geometry, kind, when, object, list, relation,
// editor_hint, external, document, optional_document, replays_trajectory,
// derived and on_read (see SceneReader for their contracts). The objects are
// mutable when reading and const when writing; checks are run by the reader
// only.

#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/io/strict_json.h"
#include "dtmpc/route/route.h"
#include "dtmpc/scenario/scenario.h"

#include "benchmark_json.h"

namespace dtmpc::internal::scene_fields {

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

inline const KindNames<AgentBehavior::Kind> kBehaviorKinds = {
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

inline const KindNames<IntersectionSpec::Kind> kIntersectionKinds = {
    {{"yield", IntersectionSpec::Kind::kYield},
     {"right_of_way", IntersectionSpec::Kind::kRightOfWay}},
    [](const std::string&, const std::string&, const std::vector<std::string>&,
       const std::vector<std::string>& takers) {
      return "applies only to " + join(takers) + " intersections";
    }};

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

}  // namespace dtmpc::internal::scene_fields
