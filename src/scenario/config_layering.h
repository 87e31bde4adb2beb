#pragma once
// Layering of a scenario's run configuration, last wins (the order documented
// in dtmpc/scenario/scenario_loader.h): the defaults file's "config", the
// scenario's "config" deep-merged over it, the scenario's top-level
// "duration_s", then the "dotted.path=value" overrides (the CLI's --set).
// Every failure is a ScenarioError naming the file and the JSON pointer; an
// error in a value an override set says so ("(set by override ...)").

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/config.h"

namespace dtmpc::internal {

/// Checks a defaults document: {"config": {...}} (and an optional "$schema")
/// whose config is valid and sets every key config_to_json() writes.
void check_defaults(const nlohmann::json& defaults, const std::string& file);

/// The run configuration of the scenario document `scenario` (already checked
/// for unknown top-level keys) over the checked `defaults`, with `overrides`
/// applied last. `file` labels errors in the scenario and the overrides.
RunConfig layered_config(const nlohmann::json& scenario, const nlohmann::json& defaults,
                         const std::string& file, const std::vector<std::string>& overrides);

}  // namespace dtmpc::internal
