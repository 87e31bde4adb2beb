// Scenario files: loading by name or path, the scenario directory, and the
// scenario <-> document functions of scenario_loader.h, built from the strict
// reader (strict_json.h), the scene (scene_json.h), the configuration
// (config_json.cc) and its layering (config_layering.h).

#include "dtmpc/scenario/scenario_loader.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "dtmpc/io/strict_json.h"

#include "config_layering.h"
#include "scene_json.h"

#ifndef DTMPC_SOURCE_SCENARIO_DIR
#error "DTMPC_SOURCE_SCENARIO_DIR must be defined (src/CMakeLists.txt)"
#endif

namespace dtmpc {

const RouteSpec& Scenario::route(const std::string& id) const {
  for (const RouteSpec& r : routes) {
    if (r.id == id) return r;
  }
  throw std::out_of_range("scenario '" + name + "' has no route '" + id + "'");
}

namespace {

namespace fs = std::filesystem;
using internal::fail;
using internal::json;
using internal::json_quoted;

Scenario build_scenario(const json& doc, const json& defaults, const std::string& file,
                        const std::string& defaults_file,
                        const std::vector<std::string>& overrides) {
  internal::check_defaults(defaults, defaults_file);
  Scenario s;
  s.source = file;
  internal::read_scene(doc, file, &s);
  s.config = internal::layered_config(doc, defaults, file, overrides);
  return s;
}

}  // namespace

Scenario scenario_from_json(const nlohmann::json& scenario, const nlohmann::json& defaults,
                            const std::string& file, const std::string& defaults_file,
                            const std::vector<std::string>& overrides) {
  return build_scenario(scenario, defaults, file, defaults_file, overrides);
}

nlohmann::json builtin_defaults() { return {{"config", config_to_json(RunConfig{})}}; }

nlohmann::json scenario_to_json(const Scenario& s) {
  json doc = internal::scene_to_json(s);
  doc["config"] = config_to_json(s.config);
  return doc;
}

std::string scenario_directory() {
  const char* env = std::getenv("DTMPC_SCENARIO_DIR");
  if (env != nullptr && *env != '\0') return env;
  return DTMPC_SOURCE_SCENARIO_DIR;
}

std::vector<std::string> list_scenarios(const std::string& directory) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) fail(directory, "", "not a directory");
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".json" || !entry.is_regular_file(ec)) continue;
    const std::string file = p.filename().string();
    if (file == "defaults.json" || file == "schema.json") continue;
    names.push_back(p.stem().string());
  }
  if (ec) fail(directory, "", "cannot list: " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

Scenario load_scenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const bool is_name = name_or_path.find('/') == std::string::npos &&
                       !name_or_path.ends_with(".json") && !name_or_path.empty();
  std::string file = name_or_path;
  if (is_name) {
    const std::string directory = scenario_directory();
    file = (fs::path(directory) / (name_or_path + ".json")).string();
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      std::string available;
      if (fs::is_directory(directory, ec)) available = internal::join(list_scenarios(directory));
      fail(file, "",
           "no scenario named " + json_quoted(name_or_path) + " in " + directory +
               " (available: " + (available.empty() ? "none" : available) + ")");
    }
  }
  const json doc = read_json_file(file);
  const fs::path parent = fs::path(file).parent_path();
  const std::string defaults_file =
      (parent.empty() ? fs::path("defaults.json") : parent / "defaults.json").string();
  // A scenario in a folder of its own (saved from the dashboard, imported,
  // written by hand) has no defaults.json beside it: the built-in defaults,
  // which equal scenarios/defaults.json, stand in for one.
  std::error_code ec;
  if (!fs::exists(defaults_file, ec)) {
    return build_scenario(doc, builtin_defaults(), file, kBuiltInDefaults, overrides);
  }
  const json defaults = read_json_file(defaults_file);
  return build_scenario(doc, defaults, file, defaults_file, overrides);
}

}  // namespace dtmpc
