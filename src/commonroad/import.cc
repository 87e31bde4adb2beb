// CommonRoad document -> dtmpc scenario document (import.h).

#include "dtmpc/commonroad/import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "dtmpc/commonroad/covering.h"
#include "dtmpc/commonroad/occupancy.h"
#include "dtmpc/route/route.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/goal.h"

#include "lanelet_network.h"

namespace dtmpc::commonroad {
namespace {

using nlohmann::json;

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string joined(const std::vector<std::string>& ids, const char* sep = ", ") {
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : sep) + id;
  return out;
}

json point_json(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

// Length over which the ego route moves sideways to pass through the goal
// region's centre [m].
constexpr double kGoalBlendM = 30.0;
// Slack on a goal's orientation interval when choosing the goal's lanelets
// by their direction [rad] (20 degrees).
constexpr double kGoalHeadingSlackRad = 0.35;

// Distance from p to the polyline [m].
double polyline_distance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d ab = line[i] - line[i - 1];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - line[i - 1]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (line[i - 1] + t * ab - p).norm());
  }
  if (line.size() == 1) best = (p - line.front()).norm();
  return best;
}

// A box's pose at a state of its obstacle.
struct Footprint {
  Eigen::Vector2d centre;
  double heading;
};

// How a box of an obstacle's shape (given in the shape's frame) moves with
// the obstacle: as the primitive it covers is placed (occupancy.h).
Footprint place_box(const ShapePart& part, const Box& b, const ObstacleState& s) {
  const double psi = s.orientation_rad;
  switch (part.kind) {
    case ShapePart::Kind::kRectangle:
    case ShapePart::Kind::kCircle:
      // Translated only; a rectangle's box turns about the rectangle's centre.
      {
        const Eigen::Vector2d off = b.center - part.center;
        const double c = std::cos(psi), sn = std::sin(psi);
        const Eigen::Vector2d r(c * off.x() - sn * off.y(), sn * off.x() + c * off.y());
        return {part.center + s.position + r, b.heading_rad + psi};
      }
    case ShapePart::Kind::kPolygon: {
      const Eigen::Vector2d g = polygon_centroid(part.vertices);
      const Eigen::Vector2d off = b.center - g;
      const double c = std::cos(psi), sn = std::sin(psi);
      return {
          g + s.position + Eigen::Vector2d(c * off.x() - sn * off.y(), sn * off.x() + c * off.y()),
          b.heading_rad + psi};
    }
  }
  return {s.position, psi};
}

class Importer {
 public:
  Importer(const Document& doc, const ImportOptions& options)
      : doc_(doc), options_(options), net_(doc) {
    for (const Warning& w : doc.warnings) warn(w.line, w.message);
    for (const auto& [left, right] : net_.inferred()) {
      warn(net_.lanelet(left).line,
           "lanelets " + left + " and " + right + " share a bound (" + left + "'s right is " +
               right +
               "'s left) but the file names no neighbour there: dtmpc treats them as "
               "same-direction neighbours, between which a route may change lanes");
    }
  }

  ImportResult run() {
    if (!(options_.existence_probability >= 0.0 && options_.existence_probability <= 1.0)) {
      throw ImportError(doc_.file, 0,
                        "existence probability must lie in [0, 1], got " +
                            fixed(options_.existence_probability, 3));
    }
    const PlanningProblem& pp = planning_problem();
    t0_ = pp.time_step;
    default_limit_ = options_.default_speed_limit_mps.value_or(std::max(13.89, pp.velocity_mps));
    if (!(default_limit_ > 0.0)) {
      throw ImportError(doc_.file, 0, "the default speed limit must be > 0 m/s");
    }
    json doc = json::object();
    doc["name"] = doc_.benchmark_id;
    const std::string ego_route = ego(pp, &doc);
    doc["goal"] = goal(pp);
    agents(&doc, ego_vertices_);
    doc["routes"] = routes_;
    doc["ego"]["route"] = ego_route;
    doc["commonroad"] = {{"benchmark_id", doc_.benchmark_id},
                         {"version", doc_.version},
                         {"planning_problem_id", pp.id},
                         {"time_step_s", doc_.time_step_s},
                         {"initial_time_step", t0_}};
    if (const std::optional<double> d = duration(pp)) doc["duration_s"] = *d;
    doc["description"] =
        "Imported from CommonRoad " + doc_.benchmark_id + " (format " + doc_.version +
        "), planning problem " + pp.id + ": " + std::to_string(doc_.lanelets.size()) +
        " lanelets, " + std::to_string(doc["agents"].size()) + " obstacles, ego route " +
        ego_route + " (" + fixed(ego_route_length_, 1) + " m). Mapping: docs/commonroad.md.";
    const int steps = std::max(1, static_cast<int>(std::lround(6.0 / doc_.time_step_s)));
    doc["config"] = {{"horizon", {{"sample_time_s", doc_.time_step_s}, {"num_steps", steps}}},
                     {"vehicle",
                      {{"length_m", kEgoVehicle.length_m},
                       {"width_m", kEgoVehicle.width_m},
                       {"lf_m", kEgoVehicle.a_m},
                       {"lr_m", kEgoVehicle.b_m}}},
                     {"limits", {{"corridor_half_width_m", corridor_m_}}}};
    return {std::move(doc), std::move(warnings_)};
  }

 private:
  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw ImportError(doc_.file, line, reason);
  }
  void warn(int line, const std::string& message) {
    warnings_.push_back(doc_.file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
  }

  const PlanningProblem& planning_problem() {
    const auto& pps = doc_.planning_problems;
    if (pps.empty()) {
      fail(doc_.root_line,
           "the file has no <planningProblem>: it is a map without a task for the ego (no "
           "initial state, no goal), so there is nothing to plan");
    }
    std::vector<std::string> ids;
    for (const PlanningProblem& p : pps) ids.push_back(p.id);
    if (options_.planning_problem_id) {
      for (const PlanningProblem& p : pps) {
        if (p.id == *options_.planning_problem_id) return p;
      }
      fail(0, "no planning problem " + *options_.planning_problem_id +
                  " (planning problems: " + joined(ids) + ")");
    }
    if (pps.size() > 1) {
      warn(pps.front().line, "the file has " + std::to_string(pps.size()) + " planning problems (" +
                                 joined(ids) + "): solving the first, " + pps.front().id +
                                 " (choose another with --planning-problem)");
    }
    return pps.front();
  }

  double t_of(int step) const { return (step - t0_) * doc_.time_step_s; }

  // Adds (or finds) the route along `path` and returns its id.
  std::string add_route(const LaneletPath& path, std::vector<Eigen::Vector2d> vertices,
                        const std::string& label, double* length = nullptr) {
    std::vector<std::string> ids;
    for (const PathStep& s : path) ids.push_back(s.lanelet);
    std::string id = label.empty() ? "lanelets_" + joined(ids, "_") : label;
    for (const json& r : routes_) {
      if (r["points"] == vertices_json(vertices)) return r["id"];
    }
    for (int n = 2;
         std::any_of(routes_.begin(), routes_.end(), [&](const json& r) { return r["id"] == id; });
         ++n) {
      id = (label.empty() ? "lanelets_" + joined(ids, "_") : label) + "#" + std::to_string(n);
    }
    // Speed limit: the lowest maximum-speed sign on the route's lanelets.
    std::set<double> limits;
    for (const PathStep& s : path) {
      for (const std::string& sign : net_.lanelet(s.lanelet).traffic_signs) {
        if (const auto v = doc_.signs.at(sign).max_speed_mps) limits.insert(*v);
      }
    }
    if (limits.size() > 1) {
      warn(net_.lanelet(path.front().lanelet).line,
           "route " + id + ": its lanelets have speed limits from " + fixed(*limits.begin()) +
               " to " + fixed(*limits.rbegin()) +
               " m/s; a dtmpc route has one limit: the lowest applies to all of it");
    }
    const double limit = limits.empty() ? default_limit_ : *limits.begin();
    if (length) *length = Route(vertices).length();
    routes_.push_back({{"id", id},
                       {"speed_limit_mps", limit},
                       {"lane_half_width_m", path.empty() ? 1.75 : net_.half_width(path)},
                       {"points", vertices_json(vertices)}});
    return id;
  }
  static json vertices_json(const std::vector<Eigen::Vector2d>& v) {
    json out = json::array();
    for (const Eigen::Vector2d& p : v) out.push_back(point_json(p));
    return out;
  }

  // Lanelets the goal's positions lie on.
  std::vector<std::string> goal_lanelets(const PlanningProblem& pp) const {
    std::vector<std::string> out;
    auto add = [&](const std::vector<std::string>& ids) {
      for (const std::string& id : ids) {
        if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
      }
    };
    for (const GoalState& g : pp.goals) {
      add(g.lanelets);
      // Where the goal gives an orientation, the lanelets driven in it (as
      // the goal's own heading interval, widened by kGoalHeadingSlackRad):
      // a goal polygon over an intersection lies on crossing lanelets too.
      auto on = [&](const Eigen::Vector2d& p) {
        std::vector<std::string> ids = net_.containing(p);
        if (!g.orientation_rad) return ids;
        std::vector<std::string> aligned;
        for (const std::string& id : ids) {
          const double dir = net_.direction_at(id, p);
          const std::array<double, 2> wide = {g.orientation_rad->lo - kGoalHeadingSlackRad,
                                              g.orientation_rad->hi + kGoalHeadingSlackRad};
          if (angle_in_interval(dir, wide)) aligned.push_back(id);
        }
        return aligned.empty() ? ids : aligned;
      };
      for (const Region& r : regions_of(g.shape)) {
        if (r.kind == Region::Kind::kCircle) {
          add(on(r.center));
          continue;
        }
        add(on(polygon_centroid(r.vertices)));
        for (const Eigen::Vector2d& p : r.vertices) add(on(p));
      }
    }
    return out;
  }

  // The route shifted sideways over its last kGoalBlendM before the goal so
  // that it passes through the centre of the first goal state's first region
  // (a goal region is where the recorded vehicle was, not always the lane's
  // centre), by at most the corridor: the shifted route stays where the ego
  // may drive. Unchanged when the centre is within 0.3 m of it, behind the
  // ego or beyond the route's end.
  std::vector<Eigen::Vector2d> through_goal(std::vector<Eigen::Vector2d> v,
                                            const PlanningProblem& pp, double s_ego) {
    const GoalState& g = pp.goals.front();
    if (g.shape.empty() || v.size() < 3) return v;
    const Region r = region_of(g.shape.front());
    const Eigen::Vector2d c =
        r.kind == Region::Kind::kCircle ? r.center : polygon_centroid(r.vertices);
    const Route route(v);
    const FrenetPoint f = route.cartesian_to_frenet(c.x(), c.y());
    if (std::abs(f.d) < 0.3 || f.s <= s_ego + 1.0 || f.s >= route.length()) return v;
    const double shift = std::clamp(f.d, -corridor_m_, corridor_m_);
    const double blend = std::min(kGoalBlendM, f.s - s_ego);
    std::vector<double> arc = {0.0};
    for (std::size_t i = 1; i < v.size(); ++i) arc.push_back(arc.back() + (v[i] - v[i - 1]).norm());
    std::vector<Eigen::Vector2d> out = v;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d t =
          (v[std::min(i + 1, v.size() - 1)] - v[i == 0 ? 0 : i - 1]).normalized();
      const double x = std::clamp((arc[i] - (f.s - blend)) / blend, 0.0, 1.0);
      const double w = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));  // C2 smootherstep
      out[i] = v[i] + w * shift * Eigen::Vector2d(-t.y(), t.x());
    }
    warn(g.position_line,
         "the goal region's centre lies " + fixed(std::abs(f.d)) + " m " +
             (f.d > 0 ? "left" : "right") + " of the lanes' centre: the ego route moves " +
             fixed(std::abs(shift)) + " m towards it over the " + fixed(blend, 0) + " m before it");
    return out;
  }

  std::string ego(const PlanningProblem& pp, json* doc) {
    const std::vector<std::string> starts = net_.containing(pp.position, pp.orientation_rad);
    if (starts.empty()) {
      fail(pp.line, "the planning problem's initial position (" + fixed(pp.position.x()) + ", " +
                        fixed(pp.position.y()) + ") lies on no lanelet driven in its orientation");
    }
    const bool positioned = std::all_of(pp.goals.begin(), pp.goals.end(),
                                        [](const GoalState& g) { return g.has_position(); });
    LaneletPath path;
    if (positioned) {
      const std::vector<std::string> targets = goal_lanelets(pp);
      if (targets.empty()) {
        fail(pp.goals.front().position_line,
             "the goal position lies on no lanelet, so no route can lead there");
      }
      // Fewest lane changes, then the shortest (shortest_path's cost).
      std::pair<int, double> best{std::numeric_limits<int>::max(),
                                  std::numeric_limits<double>::infinity()};
      for (const std::string& s : starts) {
        const auto p = net_.shortest_path(s, targets);
        if (!p) continue;
        std::pair<int, double> cost{0, 0.0};
        for (std::size_t i = 1; i < p->size(); ++i) {
          if ((*p)[i].via == PathStep::Via::kLaneChange) {
            ++cost.first;
          } else {
            cost.second += net_.lanelet((*p)[i].lanelet).length();
          }
        }
        if (cost < best) {
          best = cost;
          path = *p;
        }
      }
      if (path.empty()) {
        fail(pp.goals.front().position_line,
             "no lanelet path (successors and same-direction lane changes) leads from lanelet " +
                 joined(starts) + " to the goal lanelets " + joined(targets));
      }
    } else {
      // No goal position: follow the road, straight through intersections,
      // far enough for the run.
      path.push_back({starts.front(), PathStep::Via::kStart, 0.0});
      double ahead = net_.lanelet(starts.front()).length();
      double needed = 100.0;
      for (const GoalState& g : pp.goals) {
        if (g.time_steps)
          needed = std::max(needed, 100.0 + pp.velocity_mps * t_of(g.time_steps->hi) * 1.5);
      }
      std::set<std::string> seen = {starts.front()};
      while (ahead < needed) {
        const auto next = net_.straight_successor(path.back().lanelet);
        if (!next || seen.count(*next)) break;
        seen.insert(*next);
        path.push_back({*next, PathStep::Via::kSuccessor, 0.0});
        ahead += net_.lanelet(*next).length();
      }
      std::vector<std::string> ids;
      for (const PathStep& s : path) ids.push_back(s.lanelet);
      warn(pp.goals.front().line,
           "the goal has no position: the ego route follows successors (straight through "
           "intersections) over lanelets " +
               joined(ids));
    }
    // Lane changes in the first section start at the ego's position.
    for (std::size_t i = 1; i < path.size() && path[i].via == PathStep::Via::kLaneChange; ++i) {
      path[i].change_at = net_.fraction_along(path.front().lanelet, pp.position);
    }
    for (const PathStep& s : path) {
      for (const std::string& light : net_.lanelet(s.lanelet).traffic_lights) {
        warn(net_.lanelet(s.lanelet).line, "the ego route passes traffic light " + light +
                                               " on lanelet " + s.lanelet +
                                               ", which dtmpc does not model");
      }
    }
    std::vector<Eigen::Vector2d> vertices = net_.centerline(path);
    corridor_m_ = std::max(kMinCorridorM, net_.narrowest_half_width(path) -
                                              0.5 * kEgoVehicle.width_m - kCorridorMarginM);
    // The ego lies on the path's first lanelet: its position along the route
    // is sought there (a route that returns to its start, a lap, passes the
    // start twice).
    const double s_hint = net_.fraction_along(path.front().lanelet, pp.position) *
                          net_.lanelet(path.front().lanelet).length();
    if (positioned) vertices = through_goal(vertices, pp, s_hint);
    ego_vertices_ = vertices;
    const std::string id = add_route(path, vertices, "", &ego_route_length_);
    const FrenetPoint f =
        Route(vertices).cartesian_to_frenet(pp.position.x(), pp.position.y(), s_hint);
    (*doc)["ego"] = {{"s_m", std::clamp(f.s, 0.0, ego_route_length_)},
                     {"d_m", f.d},
                     {"speed_mps", pp.velocity_mps},
                     {"heading_rad", pp.orientation_rad}};
    if (f.s < 0.0 || f.s > ego_route_length_) {
      warn(pp.line, "the ego's initial position projects beyond its route's ends");
    }
    return id;
  }

  json goal(const PlanningProblem& pp) {
    json states = json::array();
    for (const GoalState& g : pp.goals) {
      json s = json::object();
      if (g.time_steps) {
        if (g.time_steps->hi < t0_) {
          fail(g.line, "the goal's time window ends at time step " + fixed(g.time_steps->hi, 0) +
                           ", before the initial time step " + std::to_string(t0_));
        }
        s["time_s"] = json::array({std::max(0.0, (g.time_steps->lo - t0_) * doc_.time_step_s),
                                   (g.time_steps->hi - t0_) * doc_.time_step_s});
      }
      if (g.velocity_mps) {
        if (g.velocity_mps->hi < 0.0) fail(g.line, "a goal velocity below 0 m/s cannot be reached");
        s["speed_mps"] = json::array({std::max(0.0, g.velocity_mps->lo), g.velocity_mps->hi});
      }
      if (g.orientation_rad) {
        s["heading_rad"] = json::array({g.orientation_rad->lo, g.orientation_rad->hi});
      }
      // A shape group is the union of its primitives: the ego is in the goal
      // position when it is in one of them.
      json polygons = json::array();
      json circles = json::array();
      for (const Region& r : regions_of(g.shape)) {
        if (r.kind == Region::Kind::kCircle) {
          circles.push_back({{"center", point_json(r.center)}, {"radius_m", r.radius_m}});
        } else {
          polygons.push_back(vertices_json(r.vertices));
        }
      }
      for (const std::string& id : g.lanelets)
        polygons.push_back(vertices_json(net_.lanelet(id).polygon()));
      if (!polygons.empty()) s["polygons"] = std::move(polygons);
      if (!circles.empty()) s["circles"] = std::move(circles);
      states.push_back(std::move(s));
    }
    return {{"states", std::move(states)}};
  }

  std::optional<double> duration(const PlanningProblem& pp) const {
    std::optional<double> d;
    for (const GoalState& g : pp.goals) {
      if (g.time_steps) d = std::max(d.value_or(0.0), t_of(static_cast<int>(g.time_steps->hi)));
    }
    if (!d) {
      for (const Obstacle& o : doc_.obstacles) {
        const int last = o.trajectory.empty() ? o.initial.time_step : o.trajectory.back().time_step;
        if (last > t0_) d = std::max(d.value_or(0.0), t_of(last));
      }
    }
    if (d && !(*d > 0.0)) fail(pp.line, "the goal's time window ends at the initial time step");
    return d;
  }

  // The lanelet path an obstacle drives along its states.
  LaneletPath obstacle_path(const std::vector<Footprint>& poses) const {
    std::vector<std::vector<std::string>> cands;
    for (const Footprint& f : poses) cands.push_back(net_.containing(f.centre, f.heading));
    auto run_length = [&](const std::string& id, std::size_t k) {
      std::size_t n = 0;
      while (k + n < cands.size() &&
             std::find(cands[k + n].begin(), cands[k + n].end(), id) != cands[k + n].end()) {
        ++n;
      }
      return n;
    };
    auto pick = [&](const std::vector<std::string>& options, std::size_t k) {
      std::string best;
      std::size_t best_n = 0;
      for (const std::string& id : options) {
        const std::size_t n = run_length(id, k);
        if (n > best_n) {
          best = id;
          best_n = n;
        }
      }
      return best;
    };
    LaneletPath path;
    for (std::size_t k = 0; k < cands.size(); ++k) {
      if (cands[k].empty()) continue;
      const std::string cur = path.empty() ? "" : path.back().lanelet;
      if (!cur.empty() && std::find(cands[k].begin(), cands[k].end(), cur) != cands[k].end())
        continue;
      if (cur.empty()) {
        path.push_back({pick(cands[k], k), PathStep::Via::kStart, 0.0});
        continue;
      }
      const Lanelet& l = net_.lanelet(cur);
      std::vector<std::string> succ, adj;
      for (const std::string& c : cands[k]) {
        if (std::find(l.successors.begin(), l.successors.end(), c) != l.successors.end())
          succ.push_back(c);
        if (net_.adjacent_left(cur) == c || net_.adjacent_right(cur) == c) adj.push_back(c);
      }
      if (!succ.empty()) {
        path.push_back({pick(succ, k), PathStep::Via::kSuccessor, 0.0});
      } else if (!adj.empty()) {
        std::size_t base = path.size() - 1;
        while (base > 0 && path[base].via == PathStep::Via::kLaneChange) --base;
        const double len = std::max(1.0, net_.lanelet(path[base].lanelet).length());
        const double at = net_.fraction_along(path[base].lanelet, poses[k].centre) -
                          0.5 * kLaneChangeLength / len;
        path.push_back({pick(adj, k), PathStep::Via::kLaneChange, std::clamp(at, 0.0, 1.0)});
      } else {
        const std::string next = pick(cands[k], k);
        const auto link = net_.shortest_path(cur, {next});
        if (!link) break;  // leaves the network here: the route ends
        path.insert(path.end(), link->begin() + 1, link->end());
      }
    }
    return path;
  }

  // One piece of an obstacle in the planner's world: a box and its pose at
  // each kept state.
  struct Piece {
    double length_m = 0.0, width_m = 0.0;
    std::vector<Footprint> poses;
  };

  // A box turned by a quarter or half turn so that its length axis is the
  // one closest to `psi` (an agent drives along its length axis).
  static Box aligned(Box b, double psi) {
    if (std::abs(std::sin(b.heading_rad - psi)) > std::abs(std::cos(b.heading_rad - psi))) {
      b.heading_rad += 0.5 * std::numbers::pi;
      std::swap(b.length_m, b.width_m);
    }
    if (std::cos(b.heading_rad - psi) < 0.0) b.heading_rad += std::numbers::pi;
    b.heading_rad = std::remainder(b.heading_rad, 2.0 * std::numbers::pi);
    return b;
  }

  static std::string describe(const Shape& shape) {
    int rect = 0, circ = 0, poly = 0;
    for (const ShapePart& p : shape) {
      (p.kind == ShapePart::Kind::kRectangle ? rect
       : p.kind == ShapePart::Kind::kCircle  ? circ
                                             : poly)++;
    }
    std::vector<std::string> parts;
    auto name = [&](int n, const char* one) {
      if (n > 0) parts.push_back(std::to_string(n) + " " + one + (n > 1 ? "s" : ""));
    };
    name(rect, "rectangle");
    name(circ, "circle");
    name(poly, "polygon");
    return (shape.size() > 1 ? "a shape group of " : "") + joined(parts);
  }

  static bool only_rectangles(const Shape& shape) {
    return std::all_of(shape.begin(), shape.end(),
                       [](const ShapePart& p) { return p.kind == ShapePart::Kind::kRectangle; });
  }

  // The boxes of a dynamic obstacle over its kept states (see import.h).
  std::vector<Piece> dynamic_pieces(const Obstacle& o, const std::vector<ObstacleState>& states) {
    std::vector<Piece> pieces;
    const bool uncertain = std::any_of(states.begin(), states.end(),
                                       [](const ObstacleState& s) { return s.uncertain(); });
    if (!uncertain) {
      // The shape's cover in its own frame, moved with every state.
      double excess = 0.0;
      bool boundary = false;
      for (const ShapePart& part : o.shape) {
        const Cover c = cover_moving(region_of(part));
        excess = std::max(excess, c.max_excess_m);
        boundary = boundary || c.boundary_only;
        for (const Box& b : c.boxes) {
          Piece piece{b.length_m, b.width_m, {}};
          for (const ObstacleState& s : states) piece.poses.push_back(place_box(part, b, s));
          pieces.push_back(std::move(piece));
        }
      }
      if (!only_rectangles(o.shape) || o.shape.size() > 1) {
        warn(o.shape.front().line,
             "obstacle " + o.id + " (" + describe(o.shape) + ") is covered by " +
                 std::to_string(pieces.size()) + " box" + (pieces.size() == 1 ? "" : "es") +
                 " of the planner's object model; their ellipses reach up to " + fixed(excess) +
                 " m beyond it" + (boundary ? " (along its boundary only)" : ""));
      }
      return pieces;
    }
    // Uncertain states: the rectangle enclosing each (commonroad-io's
    // occupancy); the agent is the largest of them.
    Piece piece;
    std::vector<Box> boxes;
    for (const ObstacleState& s : states) {
      std::vector<Eigen::Vector2d> pts;
      for (const Region& r : state_occupancy(o.shape, s)) {
        if (r.kind == Region::Kind::kCircle) {
          for (const Eigen::Vector2d& c :
               rectangle_corners(2 * r.radius_m, 2 * r.radius_m, r.center, 0.0))
            pts.push_back(c);
        } else {
          pts.insert(pts.end(), r.vertices.begin(), r.vertices.end());
        }
      }
      boxes.push_back(aligned(bounding_box(pts), s.orientation_rad));
      piece.length_m = std::max(piece.length_m, boxes.back().length_m);
      piece.width_m = std::max(piece.width_m, boxes.back().width_m);
      piece.poses.push_back({boxes.back().center, boxes.back().heading_rad});
    }
    const Box shape_box = [&] {
      std::vector<Eigen::Vector2d> pts;
      for (const Region& r : regions_of(o.shape)) {
        if (r.kind == Region::Kind::kCircle) {
          pts.push_back(r.center + Eigen::Vector2d(r.radius_m, r.radius_m));
          pts.push_back(r.center - Eigen::Vector2d(r.radius_m, r.radius_m));
        } else {
          pts.insert(pts.end(), r.vertices.begin(), r.vertices.end());
        }
      }
      return bounding_box(pts);
    }();
    warn(o.initial.line, "obstacle " + o.id +
                             " has uncertain states (a position region or an orientation "
                             "interval): each is the rectangle enclosing it, as commonroad-io "
                             "computes its occupancy; the agent is the largest of them, " +
                             fixed(piece.length_m) + " m x " + fixed(piece.width_m) +
                             " m (its shape is " + fixed(shape_box.length_m) + " m x " +
                             fixed(shape_box.width_m) + " m)");
    pieces.push_back(std::move(piece));
    return pieces;
  }

  // An occupancy set as recorded states: the box around each occupancy at
  // its first and last time step, speed from the centres' displacement.
  Piece occupancy_piece(const Obstacle& o, std::vector<ObstacleState>* states) {
    Piece piece;
    states->clear();
    std::vector<Box> boxes;
    std::vector<std::pair<int, int>> steps;
    double heading = o.initial.orientation_rad;
    auto add = [&](const Regions& regions, int first, int last) {
      if (last < t0_) return;
      std::vector<Eigen::Vector2d> pts;
      for (const Region& r : regions) {
        if (r.kind == Region::Kind::kCircle) {
          for (const Eigen::Vector2d& c :
               rectangle_corners(2 * r.radius_m, 2 * r.radius_m, r.center, 0.0))
            pts.push_back(c);
        } else {
          pts.insert(pts.end(), r.vertices.begin(), r.vertices.end());
        }
      }
      Box b = bounding_box(pts);
      if (!boxes.empty() && (b.center - boxes.back().center).norm() > 1e-3) {
        const Eigen::Vector2d d = b.center - boxes.back().center;
        heading = std::atan2(d.y(), d.x());
      }
      boxes.push_back(aligned(b, heading));
      steps.push_back({std::max(first, t0_), last});
    };
    add(state_occupancy(o.shape, o.initial), o.initial.time_step, o.initial.time_step);
    for (const Occupancy& oc : o.occupancies)
      add(regions_of(oc.shape), oc.first_step, oc.last_step);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      piece.length_m = std::max(piece.length_m, boxes[k].length_m);
      piece.width_m = std::max(piece.width_m, boxes[k].width_m);
      double v = 0.0;
      if (k + 1 < boxes.size()) {
        const double dt = (steps[k + 1].first - steps[k].second) * doc_.time_step_s;
        if (dt > 0.0) v = (boxes[k + 1].center - boxes[k].center).norm() / dt;
      }
      std::vector<int> at = {steps[k].first};
      if (steps[k].second != steps[k].first) at.push_back(steps[k].second);
      for (int t : at) {
        ObstacleState s;
        s.time_step = t;
        s.position = boxes[k].center;
        s.orientation_rad = boxes[k].heading_rad;
        s.velocity_mps = v;
        if (!states->empty() && states->back().time_step >= t) continue;
        states->push_back(s);
        piece.poses.push_back({boxes[k].center, boxes[k].heading_rad});
      }
    }
    warn(o.occupancies.front().line,
         "obstacle " + o.id +
             " is predicted as an occupancy set: the agent replays the box "
             "around each occupancy, the largest " +
             fixed(piece.length_m) + " m x " + fixed(piece.width_m) +
             " m (the occupancies themselves for the judge)");
    return piece;
  }

  void agents(json* doc, const std::vector<Eigen::Vector2d>& ego_route) {
    json agents = json::array();
    for (const Obstacle& o : doc_.obstacles) {
      if (o.dynamic) {
        dynamic_agents(o, &agents);
      } else {
        static_agents(o, ego_route, &agents);
      }
    }
    (*doc)["agents"] = std::move(agents);
  }

  json agent_base(const Obstacle& o, const Piece& p, std::size_t k, std::size_t n) const {
    json agent = {{"id", n == 1 ? o.id : o.id + ":" + std::to_string(k + 1)},
                  {"length_m", p.length_m},
                  {"width_m", p.width_m},
                  {"existence_probability", options_.existence_probability}};
    // The boxes of one obstacle exist or not together: one hypothesis.
    if (n > 1) agent["group"] = "obstacle:" + o.id;
    return agent;
  }

  void dynamic_agents(const Obstacle& o, json* agents) {
    std::vector<ObstacleState> states = {o.initial};
    states.insert(states.end(), o.trajectory.begin(), o.trajectory.end());
    std::vector<Piece> pieces;
    if (!o.occupancies.empty()) {
      pieces.push_back(occupancy_piece(o, &states));
    } else {
      states.erase(std::remove_if(states.begin(), states.end(),
                                  [&](const ObstacleState& s) { return s.time_step < t0_; }),
                   states.end());
      if (!states.empty()) pieces = dynamic_pieces(o, states);
    }
    if (states.empty()) {
      warn(o.line, "obstacle " + o.id + " ends before the initial time step " +
                       std::to_string(t0_) + " (left out)");
      return;
    }
    bool negative = false;
    for (const ObstacleState& s : states) negative = negative || s.velocity_mps < 0.0;
    if (negative) {
      warn(o.line, "obstacle " + o.id +
                       " has states with a negative velocity (reversing); dtmpc's agents "
                       "report speed 0 there (the recorded positions are kept)");
    }
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const Piece& p = pieces[k];
      json agent = agent_base(o, p, k, pieces.size());
      LaneletPath path = obstacle_path(p.poses);
      std::vector<Eigen::Vector2d> vertices;
      std::string label;
      if (path.empty()) {
        if (k == 0) {
          warn(o.line, "dynamic obstacle " + o.id +
                           " drives on no lanelet in its direction; its route is its recorded "
                           "path");
        }
        for (const Footprint& f : p.poses) {
          if (vertices.empty() || (f.centre - vertices.back()).norm() >= 0.5)
            vertices.push_back(f.centre);
        }
        if (vertices.size() < 2) {
          const Eigen::Vector2d u(std::cos(p.poses[0].heading), std::sin(p.poses[0].heading));
          vertices = {p.poses[0].centre - 5.0 * u, p.poses[0].centre + 5.0 * u};
        }
        label = "path_" + agent["id"].get<std::string>();
      } else {
        vertices = net_.centerline(path);
      }
      agent["route"] = add_route(path, vertices, label);
      json trajectory = json::array();
      for (std::size_t i = 0; i < states.size(); ++i) {
        trajectory.push_back({{"t_s", t_of(states[i].time_step)},
                              {"x_m", p.poses[i].centre.x()},
                              {"y_m", p.poses[i].centre.y()},
                              {"heading_rad", p.poses[i].heading},
                              {"speed_mps", std::max(0.0, states[i].velocity_mps)}});
      }
      agent["behavior"] = {{"type", "recorded_trajectory"}, {"trajectory", std::move(trajectory)}};
      agents->push_back(std::move(agent));
    }
  }

  void static_agents(const Obstacle& o, const std::vector<Eigen::Vector2d>& ego_route,
                     json* agents) {
    std::vector<Box> boxes;
    double excess = 0.0;
    bool boundary = false;
    int far = 0;
    std::vector<Eigen::Vector2d> all;
    for (const Region& r : state_occupancy(o.shape, o.initial)) {
      const Cover c = cover_region(r);
      excess = std::max(excess, c.max_excess_m);
      boundary = boundary || c.boundary_only;
      for (const Box& b : c.boxes) {
        const double reach = 0.5 * std::hypot(b.length_m, b.width_m);
        if (polyline_distance(b.center, ego_route) - reach > kStaticRelevanceM) {
          ++far;
          continue;
        }
        // A box's heading is either of its length axis' two directions: the
        // one facing the obstacle's orientation.
        Box f = b;
        if (std::cos(f.heading_rad - o.initial.orientation_rad) < 0.0) {
          f.heading_rad = std::remainder(f.heading_rad + std::numbers::pi, 2 * std::numbers::pi);
        }
        boxes.push_back(f);
        for (const Eigen::Vector2d& q :
             rectangle_corners(b.length_m, b.width_m, b.center, b.heading_rad))
          all.push_back(q);
      }
    }
    const std::string what =
        "static obstacle " + o.id + " (" + o.type + ", " + describe(o.shape) + ")";
    if (boxes.empty()) {
      warn(o.line, what + " lies farther than " + fixed(kStaticRelevanceM, 0) +
                       " m from the ego route, beyond the planner's corridor: left out of the "
                       "planner's world (the judge checks it)");
      return;
    }
    if (!only_rectangles(o.shape) || o.shape.size() > 1 || far > 0 || boxes.size() > 1 ||
        o.initial.uncertain()) {
      warn(o.line, what + " is covered by " + std::to_string(boxes.size()) + " box" +
                       (boxes.size() == 1 ? "" : "es") +
                       " of the planner's object model; their ellipses reach up to " +
                       fixed(excess) + " m beyond it" +
                       (boundary ? "; its interior is left out (strips along its boundary)" : "") +
                       (far > 0 ? "; " + std::to_string(far) + " part" + (far == 1 ? "" : "s") +
                                      " farther than " + fixed(kStaticRelevanceM, 0) +
                                      " m from the ego route left out"
                                : ""));
    }
    // The route the obstacle's boxes stand on: the lanelet under a single
    // box, else a line along the boxes' bounding rectangle.
    const Box around = bounding_box(all);
    std::vector<Eigen::Vector2d> vertices;
    LaneletPath path;
    std::string label;
    if (boxes.size() == 1) {
      const std::vector<std::string> on = net_.containing(boxes.front().center);
      if (!on.empty()) {
        path = {{on.front(), PathStep::Via::kStart, 0.0}};
        vertices = net_.centerline(path);
        const Route r(vertices);
        const FrenetPoint f =
            r.cartesian_to_frenet(boxes.front().center.x(), boxes.front().center.y());
        if (!(f.s >= 0.0 && f.s <= r.length())) {
          vertices.clear();
          path.clear();
        }
      } else {
        warn(o.line, what + " stands on no lanelet; its route is a line along it");
      }
    }
    if (vertices.empty()) {
      const Eigen::Vector2d u(std::cos(around.heading_rad), std::sin(around.heading_rad));
      const double half = 0.5 * around.length_m + 5.0;
      vertices = {around.center - half * u, around.center + half * u};
      label = "static_" + o.id;
    }
    const std::string route = add_route(path, vertices, label);
    const Route r(vertices);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const Box& b = boxes[k];
      const Piece p{b.length_m, b.width_m, {}};
      json agent = agent_base(o, p, k, boxes.size());
      const FrenetPoint f = r.cartesian_to_frenet(b.center.x(), b.center.y());
      agent["route"] = route;
      agent["s_m"] = std::clamp(f.s, 0.0, r.length());
      agent["d_m"] = f.d;
      agent["speed_mps"] = 0.0;
      agent["behavior"] = {{"type", "static"}, {"heading_rad", b.heading_rad}};
      agents->push_back(std::move(agent));
    }
  }

  const Document& doc_;
  const ImportOptions& options_;
  LaneletNetwork net_;
  std::vector<std::string> warnings_;
  json routes_ = json::array();
  int t0_ = 0;
  double default_limit_ = 13.89;
  double ego_route_length_ = 0.0;
  std::vector<Eigen::Vector2d> ego_vertices_;
  double corridor_m_ = 3.0;
};

}  // namespace

ImportResult import_document(const Document& doc, const ImportOptions& options) {
  return Importer(doc, options).run();
}

ImportResult import_commonroad(const std::string& path, const ImportOptions& options) {
  return import_document(read_document(path), options);
}

Scenario load_commonroad_scenario(const std::string& path, const ImportOptions& options,
                                  const std::vector<std::string>& overrides,
                                  std::vector<std::string>* warnings) {
  ImportResult r = import_commonroad(path, options);
  if (warnings) *warnings = r.warnings;
  Scenario s =
      scenario_from_json(r.scenario, builtin_defaults(), path, kBuiltInDefaults, overrides);
  s.commonroad->import_warnings = std::move(r.warnings);
  return s;
}

bool is_commonroad_file(const std::string& name_or_path) { return name_or_path.ends_with(".xml"); }

Scenario load_any_scenario(const std::string& name_or_path,
                           const std::vector<std::string>& overrides,
                           const ImportOptions& options) {
  if (is_commonroad_file(name_or_path)) {
    return load_commonroad_scenario(name_or_path, options, overrides);
  }
  return load_scenario(name_or_path, overrides);
}

}  // namespace dtmpc::commonroad
