// CommonRoad document -> dtmpc scenario document (import.h).

#include "dtmpc/commonroad/import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "dtmpc/route/route.h"
#include "dtmpc/scenario/scenario_loader.h"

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

// Pose of an obstacle's rectangle centre: the state's reference point moved
// by the shape's centre offset (in the obstacle frame), turned by its
// orientation offset.
struct Footprint {
  Eigen::Vector2d centre;
  double heading;
};
Footprint footprint(const Obstacle& o, const ObstacleState& s) {
  const double c = std::cos(s.orientation_rad), sn = std::sin(s.orientation_rad);
  const Eigen::Vector2d off(c * o.shape_center.x() - sn * o.shape_center.y(),
                            sn * o.shape_center.x() + c * o.shape_center.y());
  return {s.position + off, s.orientation_rad + o.shape_orientation_rad};
}

class Importer {
 public:
  Importer(const Document& doc, const ImportOptions& options)
      : doc_(doc), options_(options), net_(doc) {
    for (const Warning& w : doc.warnings) warn(w.line, w.message);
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
    agents(&doc);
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
                      {{"length_m", CommonRoadVehicle::kLength},
                       {"width_m", CommonRoadVehicle::kWidth},
                       {"lf_m", CommonRoadVehicle::kLf},
                       {"lr_m", CommonRoadVehicle::kLr}}}};
    return {std::move(doc), std::move(warnings_)};
  }

 private:
  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw ImportError(doc_.file, line, reason);
  }
  void warn(int line, const std::string& message) {
    warnings_.push_back(doc_.file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
  }

  const PlanningProblem& planning_problem() const {
    const auto& pps = doc_.planning_problems;
    if (options_.planning_problem_id) {
      for (const PlanningProblem& p : pps) {
        if (p.id == *options_.planning_problem_id) return p;
      }
      std::vector<std::string> ids;
      for (const PlanningProblem& p : pps) ids.push_back(p.id);
      fail(0, "no planning problem " + *options_.planning_problem_id +
                  " (planning problems: " + joined(ids) + ")");
    }
    if (pps.size() > 1) {
      std::vector<std::string> ids;
      for (const PlanningProblem& p : pps) ids.push_back(p.id);
      fail(pps[1].line, "the file has " + std::to_string(pps.size()) + " planning problems (" +
                            joined(ids) + "); choose one with --planning-problem");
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
      for (const auto& poly : g.polygons) {
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const Eigen::Vector2d& p : poly) c += p / static_cast<double>(poly.size());
        add(net_.containing(c));
        for (const Eigen::Vector2d& p : poly) add(net_.containing(p));
      }
      for (const auto& circle : g.circles) add(net_.containing(circle.center));
    }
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
      double best = std::numeric_limits<double>::infinity();
      for (const std::string& s : starts) {
        const auto p = net_.shortest_path(s, targets);
        if (!p) continue;
        double len = 0.0;
        for (std::size_t i = 1; i < p->size(); ++i) {
          len += (*p)[i].via == PathStep::Via::kLaneChange ? kLaneChangeCost
                                                           : net_.lanelet((*p)[i].lanelet).length();
        }
        if (len < best) {
          best = len;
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
    const std::vector<Eigen::Vector2d> vertices = net_.centerline(path);
    const std::string id = add_route(path, vertices, "", &ego_route_length_);
    const FrenetPoint f = Route(vertices).cartesian_to_frenet(pp.position.x(), pp.position.y());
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
      json polygons = json::array();
      for (const auto& poly : g.polygons) polygons.push_back(vertices_json(poly));
      for (const std::string& id : g.lanelets)
        polygons.push_back(vertices_json(net_.lanelet(id).polygon()));
      if (!polygons.empty()) s["polygons"] = std::move(polygons);
      if (!g.circles.empty()) {
        json circles = json::array();
        for (const auto& c : g.circles)
          circles.push_back({{"center", point_json(c.center)}, {"radius_m", c.radius_m}});
        s["circles"] = std::move(circles);
      }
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
        if (l.adjacent_left == c || l.adjacent_right == c) adj.push_back(c);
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

  void agents(json* doc) {
    json agents = json::array();
    for (const Obstacle& o : doc_.obstacles) {
      std::vector<ObstacleState> states = {o.initial};
      states.insert(states.end(), o.trajectory.begin(), o.trajectory.end());
      states.erase(std::remove_if(states.begin(), states.end(),
                                  [&](const ObstacleState& s) { return s.time_step < t0_; }),
                   states.end());
      if (states.empty()) {
        warn(o.line, "obstacle " + o.id + " ends before the initial time step " +
                         std::to_string(t0_) + " (left out)");
        continue;
      }
      std::vector<Footprint> poses;
      for (const ObstacleState& s : states) poses.push_back(footprint(o, s));
      json agent = {{"id", o.id},
                    {"length_m", o.length_m},
                    {"width_m", o.width_m},
                    {"existence_probability", options_.existence_probability}};
      if (o.dynamic) {
        LaneletPath path = obstacle_path(poses);
        std::vector<Eigen::Vector2d> vertices;
        std::string label;
        if (path.empty()) {
          warn(o.line,
               "dynamic obstacle " + o.id +
                   " drives on no lanelet in its direction; its route is its recorded path");
          for (const Footprint& f : poses) {
            if (vertices.empty() || (f.centre - vertices.back()).norm() >= 0.5)
              vertices.push_back(f.centre);
          }
          if (vertices.size() < 2) {
            const Eigen::Vector2d u(std::cos(poses[0].heading), std::sin(poses[0].heading));
            vertices = {poses[0].centre - 5.0 * u, poses[0].centre + 5.0 * u};
          }
          label = "path_" + o.id;
        } else {
          vertices = net_.centerline(path);
        }
        agent["route"] = add_route(path, vertices, label);
        json trajectory = json::array();
        bool negative = false;
        for (std::size_t k = 0; k < states.size(); ++k) {
          negative = negative || states[k].velocity_mps < 0.0;
          trajectory.push_back({{"t_s", t_of(states[k].time_step)},
                                {"x_m", poses[k].centre.x()},
                                {"y_m", poses[k].centre.y()},
                                {"heading_rad", poses[k].heading},
                                {"speed_mps", std::max(0.0, states[k].velocity_mps)}});
        }
        if (negative) {
          warn(o.line, "obstacle " + o.id +
                           " has states with a negative velocity (reversing); dtmpc's agents "
                           "report speed 0 there (the recorded positions are kept)");
        }
        agent["behavior"] = {{"type", "recorded_trajectory"},
                             {"trajectory", std::move(trajectory)}};
      } else {
        const Footprint& f = poses.front();
        const std::vector<std::string> on = net_.containing(f.centre);
        LaneletPath path;
        std::vector<Eigen::Vector2d> vertices;
        std::string label;
        if (!on.empty()) {
          path = {{on.front(), PathStep::Via::kStart, 0.0}};
          vertices = net_.centerline(path);
        }
        const auto within = [&](const std::vector<Eigen::Vector2d>& v) {
          const Route r(v);
          const FrenetPoint p = r.cartesian_to_frenet(f.centre.x(), f.centre.y());
          return p.s >= 0.0 && p.s <= r.length();
        };
        if (vertices.empty() || !within(vertices)) {
          if (on.empty()) {
            warn(o.line, "static obstacle " + o.id +
                             " stands on no lanelet; its route is a 10 m "
                             "line along it");
          }
          const Eigen::Vector2d u(std::cos(f.heading), std::sin(f.heading));
          vertices = {f.centre - 5.0 * u, f.centre + 5.0 * u};
          path.clear();
          label = "static_" + o.id;
        }
        const std::string route = add_route(path, vertices, label);
        const FrenetPoint p = Route(vertices).cartesian_to_frenet(f.centre.x(), f.centre.y());
        agent["route"] = route;
        agent["s_m"] = p.s;
        agent["d_m"] = p.d;
        agent["speed_mps"] = 0.0;
        agent["behavior"] = {{"type", "static"}, {"heading_rad", f.heading}};
      }
      agents.push_back(std::move(agent));
    }
    (*doc)["agents"] = std::move(agents);
  }

  const Document& doc_;
  const ImportOptions& options_;
  LaneletNetwork net_;
  std::vector<std::string> warnings_;
  json routes_ = json::array();
  int t0_ = 0;
  double default_limit_ = 13.89;
  double ego_route_length_ = 0.0;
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
