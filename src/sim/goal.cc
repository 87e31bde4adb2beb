#include "dtmpc/sim/goal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "dtmpc/core/geometry.h"

namespace dtmpc {
namespace {

constexpr double kTimeTolerance = 1e-9;   // [s]
constexpr double kValueTolerance = 1e-9;  // interval ends, boundary of a region

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string interval_text(const std::array<double, 2>& v, const char* unit) {
  return "[" + fixed(v[0]) + ", " + fixed(v[1]) + "] " + unit;
}

bool in(const std::array<double, 2>& v, double x, double tol = kValueTolerance) {
  return x >= v[0] - tol && x <= v[1] + tol;
}

// Distance from p to the segment [a, b].
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool in_polygon_or_on_boundary(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  if (point_in_polygon(p, poly)) return true;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (segment_distance(p, poly[i], poly[(i + 1) % poly.size()]) <= kValueTolerance) return true;
  }
  return false;
}

bool position_met(const GoalState& g, const EgoSample& s) {
  if (g.polygons.empty() && g.circles.empty()) return true;
  const Eigen::Vector2d p(s.x_m, s.y_m);
  for (const auto& poly : g.polygons) {
    if (in_polygon_or_on_boundary(p, poly)) return true;
  }
  for (const GoalState::Circle& c : g.circles) {
    if ((p - c.centre).norm() <= c.radius_m + kValueTolerance) return true;
  }
  return false;
}

// The conditions of `g` that `s` fails, as text; empty when it meets them all.
std::vector<std::string> failures(const GoalState& g, const EgoSample& s) {
  std::vector<std::string> out;
  if (g.time_s && !in(*g.time_s, s.t_s, kTimeTolerance)) {
    out.push_back("time outside " + interval_text(*g.time_s, "s"));
  }
  if (!position_met(g, s)) {
    out.push_back("position (" + fixed(s.x_m) + ", " + fixed(s.y_m) +
                  ") m outside the goal position");
  }
  if (g.speed_mps && !in(*g.speed_mps, s.speed_mps)) {
    out.push_back("speed " + fixed(s.speed_mps) + " m/s outside " +
                  interval_text(*g.speed_mps, "m/s"));
  }
  if (g.heading_rad && !angle_in_interval(s.heading_rad, *g.heading_rad)) {
    out.push_back("heading " + fixed(s.heading_rad, 3) + " rad outside " +
                  interval_text(*g.heading_rad, "rad"));
  }
  return out;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += i + 1 == parts.size() ? " and " : ", ";
    out += parts[i];
  }
  return out;
}

}  // namespace

bool angle_in_interval(double heading_rad, const std::array<double, 2>& interval) {
  const double two_pi = 2.0 * std::numbers::pi;
  // The representative of heading in [lo, lo + 2 pi).
  double a = interval[0] + std::fmod(heading_rad - interval[0], two_pi);
  if (a < interval[0]) a += two_pi;
  return a <= interval[1] + kValueTolerance || a - two_pi >= interval[0] - kValueTolerance;
}

EgoSample ego_sample(double t_s, const std::vector<double>& state) {
  return {t_s, state.at(0), state.at(1), state.at(2), state.at(3)};
}

bool goal_state_met(const GoalState& goal, const EgoSample& sample) {
  return failures(goal, sample).empty();
}

bool goal_met(const GoalSpec& goal, const EgoSample& sample) {
  return std::any_of(goal.states.begin(), goal.states.end(),
                     [&](const GoalState& g) { return goal_state_met(g, sample); });
}

GoalVerdict judge_goal(const GoalSpec& goal, const std::vector<EgoSample>& samples) {
  GoalVerdict v;
  for (const EgoSample& s : samples) {
    for (std::size_t g = 0; g < goal.states.size(); ++g) {
      if (goal_state_met(goal.states[g], s)) {
        v.reached = true;
        v.time_s = s.t_s;
        v.note = "reached at t = " + fixed(s.t_s) + " s" +
                 (goal.states.size() > 1 ? " (goal state " + std::to_string(g + 1) + ")" : "");
        return v;
      }
    }
  }
  if (samples.empty()) {
    v.note = "not reached: the run has no samples";
    return v;
  }
  // The sample that came closest: fewest failed conditions, within the time
  // window when one exists.
  std::size_t best_failures = std::numeric_limits<std::size_t>::max();
  bool best_in_window = false;
  std::string best;
  for (const GoalState& g : goal.states) {
    for (const EgoSample& s : samples) {
      const bool in_window = !g.time_s || in(*g.time_s, s.t_s, kTimeTolerance);
      const std::vector<std::string> f = failures(g, s);
      const bool better = (in_window && !best_in_window) ||
                          (in_window == best_in_window && f.size() < best_failures);
      if (!better) continue;
      best_failures = f.size();
      best_in_window = in_window;
      best = "the closest sample" +
             std::string(g.time_s && in_window ? " in the time window" : "") +
             ", t = " + fixed(s.t_s) + " s, has " + joined(f);
    }
  }
  if (!best_in_window) {
    const GoalState& g = goal.states.front();
    const double last = samples.back().t_s;
    if (g.time_s && last < (*g.time_s)[0] - kTimeTolerance) {
      v.note = "not reached: the run ended at t = " + fixed(last) +
               " s, before the goal's time window " + interval_text(*g.time_s, "s");
      return v;
    }
  }
  v.note = "not reached: " + best;
  return v;
}

}  // namespace dtmpc
