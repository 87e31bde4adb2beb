#pragma once
// The scenarios the dashboard offers: the built-in directory (scenarios/,
// read-only) and a user directory where edited scenarios are saved. Every
// document goes through the CLI's strict loader (scenario_from_json with the
// built-in defaults.json), so an edit the page may run is one `dtmpc run`
// accepts, and a refused edit carries the loader's JSON pointer and reason.
//
// Saving writes atomically (io/atomic_file.h) and never replaces a file
// silently: without `overwrite` an existing name is a conflict, decided by
// the file system (hard link), not by an earlier existence check. Built-in
// names cannot be saved over.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc::server {

struct ScenarioEntry {
  std::string name;
  std::string source;  ///< "builtin" | "user"
  std::string path;    ///< the file
};

enum class SaveOutcome { kCreated, kReplaced, kExists, kBuiltinName };

class ScenarioStore {
 public:
  /// `builtin_dir` must hold defaults.json; `user_dir` is created on the first save.
  ScenarioStore(std::string builtin_dir, std::string user_dir);

  const std::string& builtin_dir() const { return builtin_dir_; }
  const std::string& user_dir() const { return user_dir_; }

  /// Built-in names first, then user names not shadowed by a built-in one.
  std::vector<ScenarioEntry> list() const;
  std::optional<ScenarioEntry> find(const std::string& name) const;

  /// The file's document as written (read_json_file: strict parse).
  nlohmann::json document(const ScenarioEntry& entry) const;

  /// Builds a scenario from a document with the built-in defaults; throws
  /// ScenarioError (file = `label`) for anything the CLI would refuse.
  Scenario build(const nlohmann::json& document, const std::string& label) const;

  /// Validates and saves `document` as <user_dir>/<name>.json (pretty
  /// printed). Throws ScenarioError when invalid (nothing written).
  SaveOutcome save(const std::string& name, const nlohmann::json& document, bool overwrite) const;

  /// A scenario name: 1-64 characters of [A-Za-z0-9_-] (no path, no dot).
  static bool valid_name(const std::string& name);

 private:
  std::string builtin_dir_;
  std::string user_dir_;
};

/// The default user scenario directory: $XDG_DATA_HOME/dtmpc/scenarios, else
/// $HOME/.local/share/dtmpc/scenarios, else ./dtmpc-scenarios.
std::string default_user_scenario_dir();

}  // namespace dtmpc::server
