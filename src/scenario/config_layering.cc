// Layering of the run configuration (config_layering.h): deep merge, the
// top-level duration and the --set overrides.

#include "config_layering.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "dtmpc/io/strict_json.h"
#include "dtmpc/scenario/limits.h"
#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc::internal {
namespace {

// Objects merge key by key; arrays and scalars (null included) replace.
void deep_merge(json& base, const json& patch) {
  if (!base.is_object() || !patch.is_object()) {
    base = patch;
    return;
  }
  for (const auto& [key, value] : patch.items()) {
    const auto it = base.find(key);
    if (it != base.end() && it->is_object() && value.is_object()) {
      deep_merge(*it, value);
    } else {
      base[key] = value;
    }
  }
}

std::vector<std::string> keys_of(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) {
    if (key != kCommentKey) keys.push_back(key);
  }
  return keys;
}

struct AppliedOverride {
  std::string pointer;  // JSON pointer of the value it set
  std::string text;
};

AppliedOverride apply_override(json& config, const std::string& text, const std::string& file) {
  const std::string label = "override " + json_quoted(text) + ": ";
  try {
    (void)json(text).dump();  // a value kept as a string must be writable to the run log
  } catch (const json::type_error&) {
    fail(file, "/config", label + "not valid UTF-8 text");
  }
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail(file, "/config", label + "expected dotted.path=value");
  }
  const std::string dotted = text.substr(0, eq);
  const std::string value_text = text.substr(eq + 1);

  json* node = &config;
  std::string pointer = "/config";
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(dotted.find('.', begin), dotted.size());
    const std::string part = dotted.substr(begin, end - begin);
    if (part.empty()) fail(file, pointer, label + "empty path component");
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) {
        std::vector<std::string> keys = keys_of(*node);
        std::sort(keys.begin(), keys.end());
        fail(file, pointer_child(pointer, part),
             label + "unknown key " + json_quoted(part) + "; accepted keys: " + join(keys));
      }
      node = &*it;
    } else if (node->is_array()) {
      const bool digits =
          std::all_of(part.begin(), part.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
      const std::size_t index = digits && part.size() < 10 ? std::stoul(part) : node->size();
      if (index >= node->size()) {
        fail(file, pointer_child(pointer, part),
             label + "no element " + json_quoted(part) + " in an array of " +
                 std::to_string(node->size()));
      }
      node = &(*node)[index];
    } else {
      fail(file, pointer,
           label + "cannot descend into " + std::string(node->type_name()) + " with " +
               json_quoted(part));
    }
    pointer = pointer_child(pointer, part);
    if (end == dotted.size()) break;
    begin = end + 1;
  }
  if (node->is_object()) {
    fail(file, pointer, label + "is an object; set its keys one by one (" + dotted + ".<key>=...)");
  }
  json value = json::parse(value_text, nullptr, /*allow_exceptions=*/false);
  *node = value.is_discarded() ? json(value_text) : std::move(value);
  return {pointer, text};
}

}  // namespace

void check_defaults(const json& defaults, const std::string& file) {
  check_keys(defaults, file, "", {"$schema", "config"});
  const auto it = defaults.find("config");
  if (it == defaults.end()) fail(file, "", "missing required key \"config\"");
  config_from_json(*it, file, "/config");
  // Every key must be set: overrides can only change keys that exist.
  const auto check_complete = [&](const auto& self, const json& have, const json& want,
                                  const std::string& path) -> void {
    for (const auto& [key, value] : want.items()) {
      const auto found = have.find(key);
      if (found == have.end()) {
        fail(file, path, "missing key " + json_quoted(key) + " (the defaults must set every key)");
      }
      if (value.is_object()) self(self, *found, value, pointer_child(path, key));
    }
  };
  check_complete(check_complete, *it, config_to_json(RunConfig{}), "/config");
}

RunConfig layered_config(const json& scenario, const json& defaults, const std::string& file,
                         const std::vector<std::string>& overrides) {
  json config = defaults.at("config");
  const auto scenario_config = scenario.find("config");
  const bool has_config = scenario_config != scenario.end();
  if (has_config) deep_merge(config, *scenario_config);
  if (const auto duration = scenario.find("duration_s"); duration != scenario.end()) {
    const double d = read_number(
        *duration, file, "/duration_s",
        both(positive(), limited_above(limits::kMaxDurationS.value, limits::kMaxDurationS.reason)));
    if (has_config && scenario_config->contains("loop") &&
        scenario_config->at("loop").contains("duration_s")) {
      fail(file, "/duration_s", "also set as /config/loop/duration_s; give it once");
    }
    if (config.contains("loop") && config["loop"].is_object()) config["loop"]["duration_s"] = d;
  }
  std::vector<AppliedOverride> applied;
  for (const std::string& o : overrides) applied.push_back(apply_override(config, o, file));
  try {
    return config_from_json(config, file, "/config");
  } catch (const ScenarioError& e) {
    for (const AppliedOverride& o : applied) {
      if (e.path == o.pointer || e.path.starts_with(o.pointer + "/")) {
        throw ScenarioError(e.file, e.path,
                            e.reason + " (set by override " + json_quoted(o.text) + ")");
      }
    }
    throw;
  }
}

}  // namespace dtmpc::internal
