#pragma once
// CommonRoad scenario -> dtmpc scenario document (scenarios/schema.json),
// for `dtmpc import-commonroad` and `dtmpc run FILE.xml` (docs/commonroad.md).
//
// Mapping (one planning problem: the one chosen, else the first, with a
// warning naming the others):
//   - ego: the planning problem's initial state (position, orientation,
//     velocity); its route is the lanelet path from the lanelet it starts on
//     to the goal's lanelets (successors, lane changes where the goal needs
//     them; a goal with an orientation on the lanelets driven in it), the
//     centerline the mean of the left and right bounds, moved sideways over
//     its last 30 m before the goal to pass through the goal region's centre
//     (by at most the corridor). A goal without a position follows
//     successors, straight through intersections.
//     The lanelet path has the fewest lane changes, then the shortest
//     length, as CommonRoad's route planner chooses it.
//   - obstacles: their shapes covered by boxes (commonroad/covering.h), one
//     agent per box. Dynamic obstacles replay their recorded trajectory
//     (behavior "recorded_trajectory"; an uncertain state as the rectangle
//     enclosing it, an occupancy set as the box around each occupancy), on a
//     route through the lanelets they drive on; static obstacles are static
//     agents with their orientation, their boxes farther than
//     kStaticRelevanceM from the ego route left out (with a warning; the
//     planner's corridor keeps it nearer than that). All go
//     through the perception model's noise and carry
//     ImportOptions::existence_probability; the boxes of one obstacle are
//     one hypothesis group.
//   - goal: every goal state, time steps in seconds from the initial state,
//     lanelet positions as the lanelets' polygons; reaching it ends the run,
//     and the run lasts until the end of the latest goal time window.
//   - speed limits: a route's limit is the lowest maximum-speed sign on its
//     lanelets, else ImportOptions::default_speed_limit_mps.
//   - the planner's corridor (limits.corridor_half_width_m, how far the
//     ego's centre may leave its reference): the narrowest lanelet's half
//     width along the ego route less half the vehicle's width and
//     kCorridorMarginM, at least kMinCorridorM, so that the planned motion
//     stays on the road (which the judge requires) wherever the lanes are
//     at least that wide.
//   - configuration: the time step becomes horizon.sample_time_s (the
//     horizon keeps 6 s); the ego vehicle's size, axle distances and
//     steering limit are those of CommonRoad vehicle type 1 (Ford Escort,
//     commonroad/vehicle_parameters.h), which the solution file states.
// Everything dtmpc does not use is named in a warning with its line; what
// would change the problem is an ImportError (document.h).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/commonroad/document.h"
#include "dtmpc/commonroad/vehicle_parameters.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc::commonroad {

struct ImportOptions {
  /// Planning problem to solve; unset = the first in the file (a warning
  /// names the others when there are several).
  std::optional<std::string> planning_problem_id;
  /// Existence probability the perception reports for every imported
  /// obstacle, in [0, 1] (all of them exist: AgentSpec::real stays true).
  double existence_probability = 1.0;
  /// Limit of routes whose lanelets carry no maximum-speed sign [m/s];
  /// unset = the larger of 13.89 m/s and the ego's initial speed.
  std::optional<double> default_speed_limit_mps;
};

/// Static obstacle parts farther than this from the ego route [m] are left
/// out of the planner's world: the planner keeps the ego within its corridor
/// around the route (limits.corridor_half_width_m: 3 m by default, the lane
/// less the vehicle in an imported scenario), so with the vehicle's half
/// diagonal (2.3 m) it cannot reach them. The judge still checks them.
inline constexpr double kStaticRelevanceM = 10.0;
/// Room kept between the ego's side and the lane's edge by the corridor [m]:
/// the corners of a vehicle 0.1 rad off its reference heading reach 0.21 m
/// beyond its sides.
inline constexpr double kCorridorMarginM = 0.25;
/// The narrowest corridor an import sets [m].
inline constexpr double kMinCorridorM = 0.2;

struct ImportResult {
  nlohmann::json scenario;            ///< a dtmpc scenario document
  std::vector<std::string> warnings;  ///< "<file>:<line>: <message>"
};

/// Imports `doc` (read_document()). Throws ImportError (with the line) when
/// the planning problem cannot be mapped: a file without a planning problem
/// (a map), an unknown planning problem id, an initial position on no
/// lanelet, a goal whose lanelets no path reaches, a goal time window ending
/// before the initial time step.
ImportResult import_document(const Document& doc, const ImportOptions& options = {});

/// read_document(path) and import_document().
ImportResult import_commonroad(const std::string& path, const ImportOptions& options = {});

/// Loads a CommonRoad file as a scenario: import_commonroad(), then the
/// strict loader over the built-in defaults with `overrides` ("dotted.path=
/// value", as load_scenario()). Warnings go to *warnings when given.
Scenario load_commonroad_scenario(const std::string& path, const ImportOptions& options,
                                  const std::vector<std::string>& overrides,
                                  std::vector<std::string>* warnings = nullptr);

/// Whether `name_or_path` names a CommonRoad file (it ends in ".xml").
bool is_commonroad_file(const std::string& name_or_path);

/// A scenario by name or path in either format, the one place that chooses
/// by format: a CommonRoad file (is_commonroad_file()) is loaded with
/// load_commonroad_scenario() and `options` (its warnings stay in
/// Scenario::commonroad), anything else with load_scenario()
/// (scenario/scenario_loader.h), which ignores `options`.
Scenario load_any_scenario(const std::string& name_or_path,
                           const std::vector<std::string>& overrides = {},
                           const ImportOptions& options = {});

}  // namespace dtmpc::commonroad
