#pragma once
// The speed J_drive aims at (v_des of eq:cost_driving_terms, also the MPCC's
// desired progress) while a goal region lies ahead of the ego (a CommonRoad
// goal: a region reached inside a time window at a speed inside an
// interval). Without a goal the planner aims at desired_speed_fraction times
// the route's speed limit, as the paper does; with one it adapts that cruise
// speed in three ways, none above the speed limit:
//  - late: when the cruise speed would not bring the ego to the middle of
//    the region by the end of the time window, it aims at the average speed
//    that does, D_mid / (t_hi - t);
//  - early: while the window has not opened, it aims no faster than the
//    average speed that reaches the middle of the region when it opens,
//    D_mid / (t_lo - t);
//  - speed interval [v_lo, v_hi]: no faster than the speed from which braking
//    at the comfortable deceleration a_c reaches the interval's upper quarter
//    point v_hi - (v_hi - v_lo) / 4 at the region's entry,
//    sqrt(v^2 + 2 a_c D_begin); and, once arriving at that speed is not early,
//    no slower than its lower quarter point.
// The function sets a cost's reference only: the chance constraints, the
// Z-plan and every hard row are the same with and without a goal.

#include <array>
#include <optional>
#include <vector>

#include "dtmpc/route/route.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// One goal state along the ego route.
struct GoalApproach {
  /// Route positions [m] of the region's first and last point (its polygons'
  /// vertices and its circles' extent); -inf / +inf for a state without a
  /// position (it is met anywhere).
  double s_begin_m = 0.0;
  double s_end_m = 0.0;
  std::optional<std::array<double, 2>> time_s;     ///< run time window [s]
  std::optional<std::array<double, 2>> speed_mps;  ///< speed interval [m/s]
};

/// The goal's states along `route`, in the goal's order. Positions are
/// projected near the route's end, where a route to a goal ends (a lap route
/// passes the goal at its start too).
std::vector<GoalApproach> goal_approaches(const GoalSpec& goal, const Route& route);

/// v_des [m/s] at run time `t_s` and ego route position `s_m` for the first
/// approach of `approaches` whose region has not been passed (s_m <= s_end);
/// `cruise_mps` (the goal-free v_des) when there is none. `speed_limit_mps`
/// bounds the result, which is >= 0; `comfort_decel_mps2` > 0.
double goal_desired_speed(const std::vector<GoalApproach>& approaches, double s_m, double t_s,
                          double cruise_mps, double speed_limit_mps, double comfort_decel_mps2);

}  // namespace dtmpc
