// planner/goal_speed.h: v_des while a goal region lies ahead.

#include "dtmpc/planner/goal_speed.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dtmpc {
namespace {

// Window of the projection of a goal's points around the route's end [m]:
// the import ends a route to a goal shortly after the goal region.
constexpr double kGoalProjectionWindowM = 200.0;

}  // namespace

std::vector<GoalApproach> goal_approaches(const GoalSpec& goal, const Route& route) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<GoalApproach> out;
  for (const GoalState& g : goal.states) {
    GoalApproach a;
    a.time_s = g.time_s;
    a.speed_mps = g.speed_mps;
    a.s_begin_m = kInf;
    a.s_end_m = -kInf;
    auto see = [&](const Eigen::Vector2d& p, double extent_m) {
      const double s =
          route.cartesian_to_frenet(p.x(), p.y(), route.length(), kGoalProjectionWindowM).s;
      a.s_begin_m = std::min(a.s_begin_m, s - extent_m);
      a.s_end_m = std::max(a.s_end_m, s + extent_m);
    };
    for (const auto& poly : g.polygons) {
      for (const Eigen::Vector2d& p : poly) see(p, 0.0);
    }
    for (const GoalState::Circle& c : g.circles) see(c.centre, c.radius_m);
    if (a.s_begin_m > a.s_end_m) {  // no position: met anywhere
      a.s_begin_m = -kInf;
      a.s_end_m = kInf;
    }
    out.push_back(a);
  }
  return out;
}

double goal_desired_speed(const std::vector<GoalApproach>& approaches, double s_m, double t_s,
                          double cruise_mps, double speed_limit_mps, double comfort_decel_mps2) {
  const GoalApproach* g = nullptr;
  for (const GoalApproach& a : approaches) {
    if (s_m <= a.s_end_m) {
      g = &a;
      break;
    }
  }
  const double limit = std::max(0.0, speed_limit_mps);
  double v = std::clamp(cruise_mps, 0.0, limit);
  if (!g) return v;
  const bool positioned = std::isfinite(g->s_begin_m) && std::isfinite(g->s_end_m);
  const double to_begin = g->s_begin_m - s_m;
  const double to_mid = positioned ? 0.5 * (g->s_begin_m + g->s_end_m) - s_m : 0.0;
  if (positioned && g->time_s) {
    const double t_lo = (*g->time_s)[0], t_hi = (*g->time_s)[1];
    // Late: the average speed that reaches the middle by the window's end.
    if (t_hi > t_s && to_mid > 0.0) v = std::max(v, std::min(limit, to_mid / (t_hi - t_s)));
    // Early: no faster than the average speed that reaches it when it opens.
    if (t_lo > t_s) v = std::min(v, std::max(0.0, to_mid) / (t_lo - t_s));
  }
  if (g->speed_mps) {
    const double lo = std::max(0.0, (*g->speed_mps)[0]), hi = std::max(lo, (*g->speed_mps)[1]);
    const double quarter = 0.25 * (hi - lo);
    if (std::isfinite(hi)) {
      const double target_hi = hi - quarter;
      const double cap =
          to_begin > 0.0 ? std::sqrt(target_hi * target_hi + 2.0 * comfort_decel_mps2 * to_begin)
                         : target_hi;
      v = std::min(v, cap);
    }
    const double target_lo = std::isfinite(hi) ? lo + quarter : lo;
    if (target_lo > 0.0) {
      const bool early =
          positioned && g->time_s && t_s + std::max(0.0, to_mid) / target_lo < (*g->time_s)[0];
      if (!early) v = std::max(v, std::min(limit, target_lo));
    }
  }
  return std::clamp(v, 0.0, limit);
}

}  // namespace dtmpc
