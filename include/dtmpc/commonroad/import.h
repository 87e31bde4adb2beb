#pragma once
// CommonRoad scenario -> dtmpc scenario document (scenarios/schema.json),
// for `dtmpc import-commonroad` and `dtmpc run FILE.xml` (docs/commonroad.md).
//
// Mapping (one planning problem):
//   - ego: the planning problem's initial state (position, orientation,
//     velocity); its route is the lanelet path from the lanelet it starts on
//     to the goal's lanelets (successors, lane changes where the goal needs
//     them), the centerline the mean of the left and right bounds. A goal
//     without a position follows successors, straight through intersections.
//   - dynamic obstacles: agents replaying their recorded trajectory
//     (behavior "recorded_trajectory"), on a route through the lanelets they
//     drive on; static obstacles: static agents with their orientation. Both
//     go through the perception model's noise and carry
//     ImportOptions::existence_probability.
//   - goal: every goal state, time steps in seconds from the initial state,
//     lanelet positions as the lanelets' polygons; reaching it ends the run,
//     and the run lasts until the end of the latest goal time window.
//   - speed limits: a route's limit is the lowest maximum-speed sign on its
//     lanelets, else ImportOptions::default_speed_limit_mps.
//   - configuration: the time step becomes horizon.sample_time_s (the
//     horizon keeps 6 s); the ego vehicle's size and axle distances are those
//     of CommonRoad vehicle type 2 (BMW 320i), which the solution file states.
// Everything dtmpc does not use is named in a warning with its line; what
// would change the problem is an ImportError (document.h).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/commonroad/document.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc::commonroad {

struct ImportOptions {
  /// Planning problem to solve; unset = the only one (an error when there
  /// are several).
  std::optional<std::string> planning_problem_id;
  /// Existence probability the perception reports for every imported
  /// obstacle, in [0, 1] (all of them exist: AgentSpec::real stays true).
  double existence_probability = 1.0;
  /// Limit of routes whose lanelets carry no maximum-speed sign [m/s];
  /// unset = the larger of 13.89 m/s and the ego's initial speed.
  std::optional<double> default_speed_limit_mps;
};

/// CommonRoad vehicle type 2 (BMW 320i) of the CommonRoad vehicle models:
/// the ego's body and axle distances in an imported scenario [m].
struct CommonRoadVehicle {
  static constexpr int kType = 2;
  static constexpr double kLength = 4.508;
  static constexpr double kWidth = 1.610;
  static constexpr double kLf = 1.156;  ///< centre of gravity to front axle
  static constexpr double kLr = 1.423;  ///< centre of gravity to rear axle
};

struct ImportResult {
  nlohmann::json scenario;            ///< a dtmpc scenario document
  std::vector<std::string> warnings;  ///< "<file>:<line>: <message>"
};

/// Imports `doc` (read_document()). Throws ImportError (with the line) when
/// the planning problem cannot be mapped: unknown planning problem id, an
/// initial position on no lanelet, a goal whose lanelets no path reaches,
/// a goal time window ending before the initial time step.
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
