#pragma once
// The scene of a scenario document <-> JSON: name, description, routes, ego,
// agents (with their scripted behaviour), occluders and intersections; the
// run configuration is config_json.cc's, its layering config_layering.h's.
//
// One visitor per scene object (the field table, scene_fields.h) lists every
// field once — its JSON key, whether it is required, its range check and the
// references it makes — and both directions run it: SceneReader
// (scene_reader.cc) checks and reads, SceneWriter (scene_writer.cc) writes. So a field cannot be
// read under one name and written under another, or written and then not read (the pattern of
// visit_config in config_json.cc).

#include <string>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc::internal {

/// Reads the scene of the top-level document `doc` into `s` (every field but
/// Scenario::config and Scenario::source). Also accepts, and leaves to the
/// caller, the top-level keys "$schema" (only its type is checked: a string),
/// "duration_s" and "config". Throws ScenarioError naming `file`, the JSON
/// pointer and the reason: unknown keys, wrong types, failed range checks,
/// references to routes that do not exist, positions beyond their route,
/// duplicate or empty ids, keys that do not apply to an object's type, and
/// agents of one group that disagree on "real".
void read_scene(const nlohmann::json& doc, const std::string& file, Scenario* s);

/// The scene members of the document read_scene() reads back into the same
/// scene: routes as their vertex list "points" (not the segments they were
/// built from), every optional field that has a value, and the lists even
/// when empty. Throws std::invalid_argument if a RouteSpec has no route.
nlohmann::json scene_to_json(const Scenario& s);

}  // namespace dtmpc::internal
