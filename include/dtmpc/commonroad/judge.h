#pragma once
// A CommonRoad solution judged as CommonRoad's own tools judge it
// (commonroad_dc.feasibility.solution_checker.valid_solution): collision-free
// against the scenario's obstacles, on the road, kinematically feasible for
// the kinematic single-track model (KS) of the vehicle type. The goal is
// judged by sim/goal.h on the executed motion (the closed loop does that).
//
//   - Obstacles (obstacle_collision): at every time step of the solution the
//     ego's rectangle (the vehicle's length x width, centred on the solution
//     state's position, turned by its orientation) against every obstacle's
//     occupancy at that time step (commonroad/occupancy.h: exact shapes,
//     uncertain states as their enclosing rectangles, occupancy sets);
//     touching counts. The first overlap is reported with the obstacle and
//     whether it came from behind (its occupancy's centre behind the ego's
//     centre along the ego's heading).
//   - Road (boundary_collision): the ego's rectangle lies inside the union of
//     the lanelets at every time step; commonroad_dc triangulates the area
//     outside the lanelets and reports a touch of it. Here: the rectangle's
//     area outside the lanelets (each lanelet cut into the convex
//     quadrilaterals between consecutive bound points) must not exceed
//     kOffRoadToleranceM2, which absorbs the rounding along shared bounds.
//   - KS feasibility (trajectory_feasibility): for every pair of consecutive
//     states some input (steering rate v_delta, acceleration a) within the
//     vehicle's bounds, held for one time step, takes the KS model from the
//     first state (its rear axle b behind the given position, its steering
//     angle the state's) to within 2 cm in x and y and 0.03 rad in
//     orientation of the second. The model clips v_delta to 0 at the
//     steering limits and a to [-a_max, a_max v_switch / v] (the positive
//     limit above v_switch) and to 0 at the speed limits; the input must
//     keep a^2 + (v psi_dot)^2 <= a_max^2 at the first state (friction
//     circle). The input is found by a bounded least-squares search (the
//     residual in x, y, velocity and orientation), as CommonRoad finds it by
//     SLSQP; the verdict is whether one exists within the tolerances.

#include <optional>
#include <string>
#include <vector>

#include "dtmpc/commonroad/document.h"
#include "dtmpc/commonroad/solution.h"
#include "dtmpc/commonroad/vehicle_parameters.h"

namespace dtmpc::commonroad {

/// Area of the ego rectangle allowed outside the lanelets [m^2] (10 cm^2).
inline constexpr double kOffRoadToleranceM2 = 1e-3;

struct ObstacleVerdict {
  bool collision_free = true;
  std::string note;      ///< "no overlap in 41 time steps with 12 obstacles" or the first overlap
  std::string obstacle;  ///< id of the first obstacle overlapped
  int time_step = -1;    ///< of the first overlap
  bool from_behind = false;
  /// Smallest distance between the ego's rectangle and an obstacle present
  /// at the same time step, over the solution [m] (0 at an overlap;
  /// infinity without obstacles).
  double min_gap_m = 0.0;
};

struct RoadVerdict {
  bool on_road = true;
  std::string note;
  int time_step = -1;           ///< the first time step off the road
  double max_outside_m2 = 0.0;  ///< largest area of the ego rectangle outside the lanelets
};

struct KsVerdict {
  bool feasible = true;
  std::string note;
  int time_step = -1;  ///< the first state of the first infeasible transition
  /// The executed motion's extremes (finite differences of the states).
  double max_abs_steering_rad = 0.0;
  double max_abs_steering_rate_radps = 0.0;
  double max_accel_mps2 = 0.0;
  double max_decel_mps2 = 0.0;
  double max_speed_mps = 0.0;
};

/// One transition of the KS model: the state [x_rear, y_rear, delta, v, psi]
/// after `dt` under the input [v_delta, a] held constant, the constraints of
/// the vehicle models applied (RK4, 20 substeps). For the tests and the judge.
std::vector<double> ks_step(const std::vector<double>& x, double v_delta, double a, double dt,
                            const VehicleParameters& p);

ObstacleVerdict judge_obstacles(const Document& doc, const std::vector<SolutionState>& states,
                                const VehicleParameters& vehicle);
RoadVerdict judge_road(const Document& doc, const std::vector<SolutionState>& states,
                       const VehicleParameters& vehicle);
/// `states` of a KS solution (steeringAngle as in solution.h), consecutive
/// time steps `dt` apart.
KsVerdict judge_ks(const std::vector<SolutionState>& states, double dt,
                   const VehicleParameters& vehicle);

}  // namespace dtmpc::commonroad
