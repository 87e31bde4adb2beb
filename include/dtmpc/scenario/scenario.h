#pragma once
// A scenario: the ground-truth world of a closed-loop run (routes, ego,
// scripted agents, occluders, intersections), what the perception reports
// about each agent (existence, phantoms), and the run configuration.
// Loaded from JSON by load_scenario(); see scenarios/schema.json and
// docs/scenarios.md for the file format.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/route/route.h"
#include "dtmpc/scenario/config.h"

namespace dtmpc {

struct RouteSpec {
  std::string id;
  std::shared_ptr<const Route> route;
  double speed_limit_mps = 13.89;
  double lane_half_width_m = 1.75;  ///< objects within it are "in the lane" (follow drive)

  /// Equal ids, limits and route geometry (the vertices; the Route objects
  /// may be different copies). Not defaulted: shared_ptr compares addresses.
  bool operator==(const RouteSpec& o) const {
    const bool same_route =
        route == o.route || (route && o.route && route->vertices() == o.route->vertices());
    return id == o.id && same_route && speed_limit_mps == o.speed_limit_mps &&
           lane_half_width_m == o.lane_half_width_m;
  }
};

struct EgoSpec {
  std::string route;  ///< id of the route the ego follows (its MPCC reference)
  double s_m = 0.0;   ///< initial position along the route
  double d_m = 0.0;   ///< initial lateral offset
  double speed_mps = 10.0;
  /// Initial heading [rad], counter-clockwise from +x; unset = the route's
  /// heading at s_m (a benchmark's initial state gives it).
  std::optional<double> heading_rad;

  bool operator==(const EgoSpec&) const = default;
};

/// One recorded state of an agent (e.g. a CommonRoad trajectory state).
struct RecordedState {
  double t_s = 0.0;          ///< time from the start of the run [s]
  double x_m = 0.0;          ///< centre of the footprint [m]
  double y_m = 0.0;          ///< [m]
  double heading_rad = 0.0;  ///< heading of the footprint's length axis [rad]
  double speed_mps = 0.0;    ///< speed along the heading [m/s], >= 0

  bool operator==(const RecordedState&) const = default;
};

/// Scripted behaviour of an agent along its route.
struct AgentBehavior {
  enum class Kind {
    kConstantSpeed,      ///< keeps its initial speed
    kStatic,             ///< stands still
    kBrakeAtTime,        ///< brakes with `decel_mps2` from `time_s` to a stop
    kBrakeAtLastMoment,  ///< cruises, then brakes with `decel_mps2` to stop exactly at `stop_s_m`
    /// Replays `trajectory`: the agent is present from its first to its last
    /// state only (before and after it is neither perceived nor collides),
    /// its pose and speed are interpolated linearly between states (the
    /// heading along the shorter arc), and its route position is the
    /// projection of that pose on its route.
    kRecordedTrajectory,
  };
  Kind kind = Kind::kConstantSpeed;
  double decel_mps2 = 4.0;
  double time_s = 0.0;
  double stop_s_m = 0.0;
  /// kBrakeAtLastMoment: after stopping, drive on (accelerating with
  /// `resume_accel_mps2` to the initial speed) once the ego has passed this
  /// position along the ego route [m]; unset = stay.
  std::optional<double> resume_after_ego_s_m;
  double resume_accel_mps2 = 2.0;
  /// kStatic: absolute heading of the standing agent [rad]; unset = its
  /// route's heading at s_m.
  std::optional<double> heading_rad;
  /// kRecordedTrajectory: at least one state, times strictly increasing.
  std::vector<RecordedState> trajectory;

  bool operator==(const AgentBehavior&) const = default;
};

struct AgentSpec {
  std::string id;
  std::string route;
  double s_m = 0.0;
  double d_m = 0.0;
  double speed_mps = 0.0;
  double length_m = 4.5;
  double width_m = 1.8;
  AgentBehavior behavior;
  /// Ground truth: whether the agent exists (false: a phantom detection).
  bool real = true;
  /// Existence probability the perception reports while unresolved.
  double existence_probability = 1.0;
  /// Time at which the perception resolves existence (reported probability
  /// becomes 1 if real, 0 if not); unset = never resolved.
  std::optional<double> resolved_at_s;
  /// Hypothesis group for the existence decision: agents of one group are
  /// real or not together (e.g. "group_a" / "group_b"); empty = own group.
  std::string group;

  bool operator==(const AgentSpec&) const = default;
};

struct OccluderSpec {
  std::string id;
  std::vector<Eigen::Vector2d> polygon;  ///< closed, counter-clockwise or clockwise

  bool operator==(const OccluderSpec&) const = default;
};

struct IntersectionSpec {
  enum class Kind {
    kYield,  ///< the ego yields to the crossing route (eq:chance_constraints_braking_MP_general)
    kRightOfWay,  ///< the ego has right of way; crossing traffic must yield at its stop line
  };
  std::string id;
  Kind kind = Kind::kYield;
  std::string crossing_route;
  double ego_merge_s_m = 0.0;       ///< s_MP along the ego route
  double crossing_merge_s_m = 0.0;  ///< merge point along the crossing route
  /// kRightOfWay: stop line of the crossing traffic along its route.
  double crossing_stop_s_m = 0.0;
  /// v_max of the crossing route used in S_req [m/s]; unset = its speed limit.
  std::optional<double> crossing_speed_mps;

  bool operator==(const IntersectionSpec&) const = default;
};

/// One goal state: the conditions the ego state must meet at one time, all of
/// them (a CommonRoad goal state). Absent conditions always hold.
struct GoalState {
  struct Circle {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius_m = 1.0;

    bool operator==(const Circle&) const = default;
  };
  /// The ego's position (the centre of its footprint) lies in one of these
  /// polygons or circles (boundary included); none of either = anywhere.
  std::vector<std::vector<Eigen::Vector2d>> polygons;
  std::vector<Circle> circles;
  std::optional<std::array<double, 2>> time_s;     ///< closed interval of the run time [s]
  std::optional<std::array<double, 2>> speed_mps;  ///< closed interval [m/s]
  /// Closed angle interval [lo, hi] [rad], hi - lo <= 2 pi; a heading is in
  /// it when one of its 2 pi multiples is.
  std::optional<std::array<double, 2>> heading_rad;

  bool operator==(const GoalState&) const = default;
};

/// The goal region: reached at the first time the ego state meets one of the
/// goal states; reaching it ends the run.
struct GoalSpec {
  std::vector<GoalState> states;  ///< at least one

  bool operator==(const GoalSpec&) const = default;
};

/// Where a scenario imported from a CommonRoad file came from; with it the
/// run is also judged as CommonRoad would (commonroad/run_judge.h) and its
/// trajectory can be written as a CommonRoad solution.
struct CommonRoadOrigin {
  std::string benchmark_id;         ///< e.g. "ZAM_Tutorial-1_1_T-1"
  std::string version;              ///< the file's commonRoadVersion, e.g. "2020a"
  std::string planning_problem_id;  ///< the planning problem the ego solves
  double time_step_s = 0.1;         ///< the file's timeStepSize [s]
  /// The planning problem's initial time step: run time t is CommonRoad time
  /// step initial_time_step + t / time_step_s.
  int initial_time_step = 0;
  /// What the import read over or could not map exactly ("<file>:<line>:
  /// <message>"; commonroad/import.h). Not part of the scenario document.
  std::vector<std::string> import_warnings;

  /// Compares what the scenario document holds (import_warnings is not part of it).
  bool operator==(const CommonRoadOrigin& o) const {
    return benchmark_id == o.benchmark_id && version == o.version &&
           planning_problem_id == o.planning_problem_id && time_step_s == o.time_step_s &&
           initial_time_step == o.initial_time_step;
  }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< file it was loaded from ("" when built in code)
  std::vector<RouteSpec> routes;
  EgoSpec ego;
  std::vector<AgentSpec> agents;
  std::vector<OccluderSpec> occluders;
  std::vector<IntersectionSpec> intersections;
  std::optional<GoalSpec> goal;                ///< unset: the run lasts loop.duration_s
  std::optional<CommonRoadOrigin> commonroad;  ///< set for imported CommonRoad scenarios
  RunConfig config;

  const RouteSpec& route(const std::string& id) const;  ///< throws std::out_of_range

  bool operator==(const Scenario&) const = default;
};

}  // namespace dtmpc
