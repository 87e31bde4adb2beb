#pragma once
// A scenario: the ground-truth world of a closed-loop run (routes, ego,
// scripted agents, occluders, intersections), what the perception reports
// about each agent (existence, phantoms), and the run configuration.
// Loaded from JSON by load_scenario(); see scenarios/schema.json and
// docs/scenarios.md for the file format.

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

  bool operator==(const EgoSpec&) const = default;
};

/// Scripted behaviour of an agent along its route.
struct AgentBehavior {
  enum class Kind {
    kConstantSpeed,      ///< keeps its initial speed
    kStatic,             ///< stands still
    kBrakeAtTime,        ///< brakes with `decel_mps2` from `time_s` to a stop
    kBrakeAtLastMoment,  ///< cruises, then brakes with `decel_mps2` to stop exactly at `stop_s_m`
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

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< file it was loaded from ("" when built in code)
  std::vector<RouteSpec> routes;
  EgoSpec ego;
  std::vector<AgentSpec> agents;
  std::vector<OccluderSpec> occluders;
  std::vector<IntersectionSpec> intersections;
  RunConfig config;

  const RouteSpec& route(const std::string& id) const;  ///< throws std::out_of_range

  bool operator==(const Scenario&) const = default;
};

}  // namespace dtmpc
