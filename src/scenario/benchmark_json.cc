// Recorded trajectories, goal region and CommonRoad origin <-> JSON
// (benchmark_json.h).

#include "benchmark_json.h"

#include <cmath>
#include <numbers>

#include "dtmpc/io/strict_json.h"

namespace dtmpc::internal {
namespace {

// A closed interval [lo, hi] whose ends pass `check`.
std::array<double, 2> read_interval(const json& j, const std::string& file, const std::string& path,
                                    const Check& check) {
  if (!j.is_array() || j.size() != 2) {
    fail(file, path,
         std::string("expected a [lo, hi] pair, got ") +
             (j.is_array() ? "an array of " + std::to_string(j.size()) : j.type_name()));
  }
  const double lo = read_number(j[0], file, pointer_child(path, 0), check);
  const double hi = read_number(j[1], file, pointer_child(path, 1), check);
  if (lo > hi) {
    fail(file, path,
         "lo must not exceed hi, got [" + format_number(lo) + ", " + format_number(hi) + "]");
  }
  return {lo, hi};
}

json interval_json(const std::array<double, 2>& v) { return json::array({v[0], v[1]}); }

GoalState read_goal_state(const json& j, const std::string& file, const std::string& path) {
  const ObjectReader r(j, file, path,
                       {"polygons", "circles", "time_s", "speed_mps", "heading_rad"});
  GoalState g;
  if (const json* polygons = r.find("polygons")) {
    expect_array(*polygons, file, r.path("polygons"));
    for (std::size_t i = 0; i < polygons->size(); ++i) {
      const std::string p = pointer_child(r.path("polygons"), i);
      std::vector<Eigen::Vector2d> polygon = read_points((*polygons)[i], file, p, 3);
      double twice_area = 0.0;
      for (std::size_t k = 0; k < polygon.size(); ++k) {
        const Eigen::Vector2d& a = polygon[k];
        const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
        twice_area += a.x() * b.y() - b.x() * a.y();
      }
      if (!(std::abs(twice_area) > 1e-9)) fail(file, p, "polygon has zero area");
      g.polygons.push_back(std::move(polygon));
    }
  }
  if (const json* circles = r.find("circles")) {
    expect_array(*circles, file, r.path("circles"));
    for (std::size_t i = 0; i < circles->size(); ++i) {
      const std::string p = pointer_child(r.path("circles"), i);
      const ObjectReader c((*circles)[i], file, p, {"center", "radius_m"});
      GoalState::Circle circle;
      circle.centre = read_point(c.require("center"), file, c.path("center"));
      circle.radius_m = c.required_number("radius_m", positive());
      g.circles.push_back(circle);
    }
  }
  if (const json* t = r.find("time_s"))
    g.time_s = read_interval(*t, file, r.path("time_s"), non_negative());
  if (const json* v = r.find("speed_mps")) {
    g.speed_mps = read_interval(*v, file, r.path("speed_mps"), non_negative());
  }
  if (const json* h = r.find("heading_rad")) {
    g.heading_rad = read_interval(*h, file, r.path("heading_rad"), any_finite());
    if ((*g.heading_rad)[1] - (*g.heading_rad)[0] > 2.0 * std::numbers::pi + 1e-12) {
      fail(file, r.path("heading_rad"), "an angle interval spans at most 2 pi");
    }
  }
  return g;
}

}  // namespace

std::vector<RecordedState> read_recorded_trajectory(const json& j, const std::string& file,
                                                    const std::string& path) {
  expect_array(j, file, path);
  if (j.empty()) fail(file, path, "needs at least one state");
  std::vector<RecordedState> states;
  states.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = pointer_child(path, i);
    const ObjectReader r(j[i], file, p, {"t_s", "x_m", "y_m", "heading_rad", "speed_mps"});
    RecordedState s;
    s.t_s = r.required_number("t_s", non_negative());
    if (!states.empty() && !(s.t_s > states.back().t_s)) {
      fail(file, r.path("t_s"),
           "times must increase strictly, got " + format_number(s.t_s) + " after " +
               format_number(states.back().t_s));
    }
    s.x_m = r.required_number("x_m", any_finite());
    s.y_m = r.required_number("y_m", any_finite());
    s.heading_rad = r.required_number("heading_rad", any_finite());
    s.speed_mps = r.required_number("speed_mps", non_negative());
    states.push_back(s);
  }
  return states;
}

json recorded_trajectory_to_json(const std::vector<RecordedState>& trajectory) {
  json out = json::array();
  for (const RecordedState& s : trajectory) {
    out.push_back({{"t_s", s.t_s},
                   {"x_m", s.x_m},
                   {"y_m", s.y_m},
                   {"heading_rad", s.heading_rad},
                   {"speed_mps", s.speed_mps}});
  }
  return out;
}

GoalSpec read_goal(const json& j, const std::string& file, const std::string& path) {
  const ObjectReader r(j, file, path, {"states"});
  const json& states = r.require("states");
  expect_array(states, file, r.path("states"));
  if (states.empty()) fail(file, r.path("states"), "needs at least one goal state");
  GoalSpec goal;
  for (std::size_t i = 0; i < states.size(); ++i) {
    goal.states.push_back(read_goal_state(states[i], file, pointer_child(r.path("states"), i)));
  }
  return goal;
}

json goal_to_json(const GoalSpec& goal) {
  json states = json::array();
  for (const GoalState& g : goal.states) {
    json s = json::object();
    if (!g.polygons.empty()) {
      json polygons = json::array();
      for (const auto& polygon : g.polygons) {
        json points = json::array();
        for (const Eigen::Vector2d& p : polygon) points.push_back(json::array({p.x(), p.y()}));
        polygons.push_back(std::move(points));
      }
      s["polygons"] = std::move(polygons);
    }
    if (!g.circles.empty()) {
      json circles = json::array();
      for (const GoalState::Circle& c : g.circles) {
        circles.push_back(
            {{"center", json::array({c.centre.x(), c.centre.y()})}, {"radius_m", c.radius_m}});
      }
      s["circles"] = std::move(circles);
    }
    if (g.time_s) s["time_s"] = interval_json(*g.time_s);
    if (g.speed_mps) s["speed_mps"] = interval_json(*g.speed_mps);
    if (g.heading_rad) s["heading_rad"] = interval_json(*g.heading_rad);
    states.push_back(std::move(s));
  }
  return {{"states", std::move(states)}};
}

CommonRoadOrigin read_commonroad_origin(const json& j, const std::string& file,
                                        const std::string& path) {
  const ObjectReader r(
      j, file, path,
      {"benchmark_id", "version", "planning_problem_id", "time_step_s", "initial_time_step"});
  CommonRoadOrigin o;
  auto non_empty = [&](const char* key) {
    std::string v = r.required_string(key);
    if (v.empty()) fail(file, r.path(key), "must not be empty");
    return v;
  };
  o.benchmark_id = non_empty("benchmark_id");
  o.version = non_empty("version");
  o.planning_problem_id = non_empty("planning_problem_id");
  o.time_step_s = r.required_number("time_step_s", positive());
  o.initial_time_step =
      read_int(r.require("initial_time_step"), file, r.path("initial_time_step"), non_negative());
  return o;
}

json commonroad_origin_to_json(const CommonRoadOrigin& o) {
  return {{"benchmark_id", o.benchmark_id},
          {"version", o.version},
          {"planning_problem_id", o.planning_problem_id},
          {"time_step_s", o.time_step_s},
          {"initial_time_step", o.initial_time_step}};
}

}  // namespace dtmpc::internal
