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
//
// CommonRoad scenarios (.xml, formats 2018b and 2020a) are offered too: the built-in
// samples in <builtin_dir>/commonroad/ and .xml files in the user directory,
// named by their file stem. Their document is what the CommonRoad importer
// converts them into (commonroad/import.h, default import options, as
// `dtmpc run FILE.xml`), a JSON scenario like any other: the editor edits
// that, and saving it writes JSON.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc::server {

struct ScenarioEntry {
  std::string name;
  std::string source;           ///< "builtin" | "user"
  std::string path;             ///< the file
  std::string format = "json";  ///< "json" | "commonroad" (.xml, converted on reading)
  /// CommonRoad: the file's commonRoadVersion as its header states it
  /// ("2018b", "2020a"; "" when the header has none).
  std::string version;
};

enum class SaveOutcome { kCreated, kReplaced, kExists, kBuiltinName };

class ScenarioStore {
 public:
  /// `builtin_dir` must hold defaults.json; `user_dir` is created on the first save.
  ScenarioStore(std::string builtin_dir, std::string user_dir);

  const std::string& builtin_dir() const { return builtin_dir_; }
  const std::string& user_dir() const { return user_dir_; }

  /// Built-in names first (JSON, then CommonRoad), then user names (JSON, then
  /// CommonRoad) not shadowed by an earlier one.
  std::vector<ScenarioEntry> list() const;
  std::optional<ScenarioEntry> find(const std::string& name) const;

  /// The file's document as written (read_json_file: strict parse); for a
  /// CommonRoad file the imported document, its import warnings ("<file>:<line>:
  /// <message>") in *warnings when given. Throws ScenarioError (the file, the
  /// reason) for a file that cannot be read or imported.
  nlohmann::json document(const ScenarioEntry& entry,
                          std::vector<std::string>* warnings = nullptr) const;

  /// The label errors about `entry`'s document name ("NAME.json", "NAME.xml").
  static std::string file_label(const ScenarioEntry& entry);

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
