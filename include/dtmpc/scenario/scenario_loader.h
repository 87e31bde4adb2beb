#pragma once
// The strict loader of scenario files and run configurations (file format:
// scenarios/schema.json, docs/scenarios.md).
//
// Strictness: every JSON object has a fixed key set and an unknown key is an
// error that names its JSON pointer and lists the accepted keys; keys named
// "$comment" are documentation and ignored everywhere. Values are type
// checked (an integer field rejects 2.5), every number must be finite, and
// every value is range checked (sigmas >= 0, lengths > 0, probabilities in
// [0, 1], ...). References between objects (ego.route, agents[].route,
// intersections[].crossing_route) must name an existing route, and ids are
// unique within each list.
//
// Every failure is a ScenarioError naming the file, the JSON pointer of the
// offending value and the reason:
//   "scenarios/phantom.json: /agents/2/behavior/decel_mps2: must be > 0, got -3"
//
// Layering of the run configuration, last wins:
//   1. the defaults.json next to the scenario file, which sets every key, or
//      the built-in defaults (config_to_json(RunConfig{}), equal to
//      scenarios/defaults.json) when there is none;
//   2. the scenario's "config" object, deep-merged over it (objects merge key
//      by key, arrays and scalars replace);
//   3. the scenario's top-level "duration_s" (= config.loop.duration_s);
//   4. "dotted.path=value" overrides (the CLI's --set), which may only
//      change keys that exist.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/io/strict_json.h"
#include "dtmpc/scenario/config.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// A scenario or configuration file that cannot be used (io/strict_json.h):
/// what() is "<file>: <path>: <reason>". read_json_file() and
/// parse_json_text() (io/strict_json.h) are the loader's parsers.
using ScenarioError = JsonError;

/// Parses a run configuration (the "config" object). Keys that are absent
/// keep the C++ in-class default; every present key is type and range
/// checked. `file` and `base_path` (the JSON pointer of `config` in its
/// document) only label errors.
RunConfig config_from_json(const nlohmann::json& config, const std::string& file,
                           const std::string& base_path = "/config");

/// Every configurable field of `config`; config_from_json() of the result
/// reproduces `config` exactly. Not written (they are not configuration):
/// DriveCost::speed_limit_mps (from the route), MpccCost::desired_progress_mps
/// (the drive term's desired speed) and the raw option maps of IpoptOptions.
nlohmann::json config_to_json(const RunConfig& config);

/// Builds a scenario from its parsed document and the parsed defaults file
/// ({"config": {...}}, which must set every configuration key). The
/// scenario's "config" is deep-merged over the defaults' before parsing.
/// `defaults_file` labels errors found in `defaults`. Scenario::source is set
/// to `file`. `overrides` are applied last, as in load_scenario().
Scenario scenario_from_json(const nlohmann::json& scenario, const nlohmann::json& defaults,
                            const std::string& file,
                            const std::string& defaults_file = "defaults.json",
                            const std::vector<std::string>& overrides = {});

/// The built-in defaults document {"config": config_to_json(RunConfig{})}:
/// the C++ in-class defaults, which equal scenarios/defaults.json (a test
/// keeps them equal). For scenarios made in code or imported (CommonRoad).
nlohmann::json builtin_defaults();

/// The scenario as a document that scenario_from_json() turns back into the
/// same scenario (with any defaults: the full configuration is written).
/// Routes are written as their vertex list "points". Throws
/// std::invalid_argument if a RouteSpec has no route.
nlohmann::json scenario_to_json(const Scenario& scenario);

/// $DTMPC_SCENARIO_DIR if set and not empty, else the source tree's
/// scenarios/ directory (fixed at compile time).
std::string scenario_directory();

/// Label of the built-in defaults in errors ("built-in defaults: ...").
inline constexpr const char* kBuiltInDefaults = "built-in defaults";

/// Loads a scenario by name ("phantom" -> <scenario_directory()>/phantom.json;
/// a name is anything without '/' that does not end in ".json") or by path,
/// of a scenario file (JSON; a CommonRoad file is loaded by
/// commonroad/import.h load_any_scenario(), which calls this for every other
/// file). The defaults are the defaults.json next to the scenario file
/// when there is one (it must set every key), else the built-in defaults.
/// `overrides` are "dotted.path=value" strings into the merged config, e.g.
/// "costs.drive.weight=2.5", "loop.planner=conventional",
/// "costs.comfort.accel_range_mps2=[-2,1]" or "costs.comfort.accel_range_mps2.0=-2";
/// the value is parsed as JSON when it parses and taken as a plain string
/// otherwise. An override of a key that does not exist, or of a whole
/// object, is an error.
Scenario load_scenario(const std::string& name_or_path,
                       const std::vector<std::string>& overrides = {});

/// Names (file names without ".json") of the scenarios in `directory`: every
/// regular *.json file except defaults.json and schema.json, sorted. Throws
/// ScenarioError if `directory` is not a directory.
std::vector<std::string> list_scenarios(const std::string& directory);

}  // namespace dtmpc
