#include "dtmpc/server/scenario_store.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "dtmpc/io/atomic_file.h"
#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc::server {

namespace fs = std::filesystem;

ScenarioStore::ScenarioStore(std::string builtin_dir, std::string user_dir)
    : builtin_dir_(std::move(builtin_dir)), user_dir_(std::move(user_dir)) {}

bool ScenarioStore::valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
}

std::vector<ScenarioEntry> ScenarioStore::list() const {
  std::vector<ScenarioEntry> out;
  for (const std::string& n : list_scenarios(builtin_dir_)) {
    out.push_back({n, "builtin", (fs::path(builtin_dir_) / (n + ".json")).string()});
  }
  std::error_code ec;
  if (fs::is_directory(user_dir_, ec)) {
    for (const std::string& n : list_scenarios(user_dir_)) {
      if (!valid_name(n)) continue;
      const bool shadowed = std::any_of(out.begin(), out.end(), [&](const ScenarioEntry& e) {
        return e.name == n && e.source == "builtin";
      });
      if (!shadowed) out.push_back({n, "user", (fs::path(user_dir_) / (n + ".json")).string()});
    }
  }
  return out;
}

std::optional<ScenarioEntry> ScenarioStore::find(const std::string& name) const {
  if (!valid_name(name)) return std::nullopt;
  std::error_code ec;
  for (const auto& [dir, source] :
       {std::pair{builtin_dir_, "builtin"}, std::pair{user_dir_, "user"}}) {
    const fs::path p = fs::path(dir) / (name + ".json");
    if (name != "defaults" && name != "schema" && fs::is_regular_file(p, ec)) {
      return ScenarioEntry{name, source, p.string()};
    }
  }
  return std::nullopt;
}

nlohmann::json ScenarioStore::document(const ScenarioEntry& entry) const {
  return read_json_file(entry.path);
}

Scenario ScenarioStore::build(const nlohmann::json& document, const std::string& label) const {
  const std::string defaults_file = (fs::path(builtin_dir_) / "defaults.json").string();
  return scenario_from_json(document, read_json_file(defaults_file), label, defaults_file);
}

SaveOutcome ScenarioStore::save(const std::string& name, const nlohmann::json& document,
                                bool overwrite) const {
  if (find(name) && find(name)->source == "builtin") return SaveOutcome::kBuiltinName;
  (void)build(document, name + ".json");  // throws ScenarioError: nothing is written
  std::error_code ec;
  fs::create_directories(user_dir_, ec);
  if (ec) {
    throw std::runtime_error("cannot create the user scenario directory " + user_dir_ + ": " +
                             ec.message());
  }
  const std::string path = (fs::path(user_dir_) / (name + ".json")).string();
  const std::string text = document.dump(2) + "\n";
  if (overwrite) {
    const bool existed = fs::exists(path, ec);
    write_file_atomically(path, text);
    return existed ? SaveOutcome::kReplaced : SaveOutcome::kCreated;
  }
  return write_new_file_atomically(path, text) ? SaveOutcome::kCreated : SaveOutcome::kExists;
}

std::string default_user_scenario_dir() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg != nullptr && *xdg == '/') return (fs::path(xdg) / "dtmpc" / "scenarios").string();
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home == '/') {
    return (fs::path(home) / ".local" / "share" / "dtmpc" / "scenarios").string();
  }
  return "dtmpc-scenarios";
}

}  // namespace dtmpc::server
