#include "dtmpc/server/scenario_store.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "dtmpc/commonroad/import.h"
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

namespace {

/// Stems of the regular `.xml` files in `directory` with a valid name, sorted
/// (none when it is not a directory).
std::vector<std::string> xml_stems(const fs::path& directory) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) return names;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".xml" || !entry.is_regular_file(ec)) continue;
    if (ScenarioStore::valid_name(p.stem().string())) names.push_back(p.stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// The commonRoadVersion attribute of a CommonRoad file's root element, read
/// from its first 4 KiB ("" when not found there).
std::string commonroad_version(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const std::string key = "commonRoadVersion=\"";
  const std::size_t at = head.find(key);
  if (at == std::string::npos) return "";
  const std::size_t end = head.find('"', at + key.size());
  if (end == std::string::npos || end - at - key.size() > 16) return "";
  return head.substr(at + key.size(), end - at - key.size());
}

/// Where a name may live, in the order list() and find() look.
struct Place {
  fs::path dir;
  const char* source;
  const char* format;
};

std::vector<Place> places(const std::string& builtin, const std::string& user) {
  return {{builtin, "builtin", "json"},
          {fs::path(builtin) / "commonroad", "builtin", "commonroad"},
          {user, "user", "json"},
          {user, "user", "commonroad"}};
}

}  // namespace

std::vector<ScenarioEntry> ScenarioStore::list() const {
  std::vector<ScenarioEntry> out;
  std::error_code ec;
  for (const Place& place : places(builtin_dir_, user_dir_)) {
    const bool json = std::string(place.format) == "json";
    const bool builtin = std::string(place.source) == "builtin";
    if (!builtin && !fs::is_directory(place.dir, ec)) continue;
    const std::vector<std::string> names =
        json ? list_scenarios(place.dir.string()) : xml_stems(place.dir);
    for (const std::string& n : names) {
      if (!valid_name(n)) continue;
      const bool shadowed =
          std::any_of(out.begin(), out.end(), [&](const ScenarioEntry& e) { return e.name == n; });
      if (shadowed) continue;
      const fs::path file = place.dir / (n + (json ? ".json" : ".xml"));
      out.push_back(
          {n, place.source, file.string(), place.format, json ? "" : commonroad_version(file)});
    }
  }
  return out;
}

std::optional<ScenarioEntry> ScenarioStore::find(const std::string& name) const {
  if (!valid_name(name) || name == "defaults" || name == "schema") return std::nullopt;
  std::error_code ec;
  for (const Place& place : places(builtin_dir_, user_dir_)) {
    const bool json = std::string(place.format) == "json";
    const fs::path p = place.dir / (name + (json ? ".json" : ".xml"));
    if (fs::is_regular_file(p, ec))
      return ScenarioEntry{name, place.source, p.string(), place.format,
                           json ? "" : commonroad_version(p)};
  }
  return std::nullopt;
}

std::string ScenarioStore::file_label(const ScenarioEntry& entry) {
  return entry.name + (entry.format == "commonroad" ? ".xml" : ".json");
}

nlohmann::json ScenarioStore::document(const ScenarioEntry& entry,
                                       std::vector<std::string>* warnings) const {
  if (entry.format != "commonroad") return read_json_file(entry.path);
  try {
    commonroad::ImportResult imported = commonroad::import_commonroad(entry.path);
    if (warnings) {
      // "<path>:<line>: ..." with the file's name only (the page shows them)
      const std::string file = fs::path(entry.path).filename().string();
      warnings->clear();
      for (std::string& w : imported.warnings) {
        if (w.starts_with(entry.path)) w = file + w.substr(entry.path.size());
        warnings->push_back(std::move(w));
      }
    }
    return std::move(imported.scenario);
  } catch (const commonroad::ImportError& e) {
    throw ScenarioError(file_label(entry), "",
                        "CommonRoad import: line " + std::to_string(e.line) + ": " + e.reason);
  }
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
