#include "dtmpc/campaign/spec.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>
#include <tuple>

#include "dtmpc/io/strict_json.h"
#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {

namespace fs = std::filesystem;
using internal::fail;
using internal::json;
using internal::ObjectReader;
using internal::pointer_child;

namespace {

constexpr const char* kBudgetModePath = "/config/solver/budget_mode";

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// 64 random bits of (campaign seed, entry label, episode index, factor position).
std::uint64_t episode_bits(std::uint64_t seed, const std::string& label, int index, int factor) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ fnv1a64(label));
  h = splitmix64(h ^ static_cast<std::uint64_t>(index));
  return splitmix64(h ^ (static_cast<std::uint64_t>(factor) + 1) * 0x9E3779B97F4A7C15ull);
}

json::json_pointer parse_pointer(const std::string& text, const std::string& file,
                                 const std::string& where) {
  if (text.empty() || text.front() != '/') {
    fail(file, where,
         "expected a JSON pointer into the scenario document (\"/ego/speed_mps\"), got " +
             internal::json_quoted(text));
  }
  try {
    return json::json_pointer(text);
  } catch (const json::exception& e) {
    fail(file, where, "malformed JSON pointer " + internal::json_quoted(text) + ": " + e.what());
  }
}

void check_label(const std::string& label, const std::string& file, const std::string& where) {
  bool ok = !label.empty() && label.size() <= 64 && label.front() != '.';
  for (char c : label) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  }
  if (!ok) {
    fail(file, where,
         "a label is 1-64 characters of [A-Za-z0-9_.-] not starting with '.' (it names a "
         "directory), got " +
             internal::json_quoted(label));
  }
}

std::string resolve_scenario_file(const std::string& name, const std::string& spec_file,
                                  const std::string& where) {
  const bool is_name =
      name.find('/') == std::string::npos && !name.ends_with(".json") && !name.empty();
  fs::path file;
  if (is_name) {
    file = fs::path(scenario_directory()) / (name + ".json");
  } else {
    file = fs::path(name);
    if (file.is_relative()) file = fs::path(spec_file).parent_path() / file;
  }
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    fail(spec_file, where,
         "no scenario file " + file.string() + " for " + internal::json_quoted(name) +
             (is_name ? " (names resolve in " + scenario_directory() + ")" : ""));
  }
  return fs::weakly_canonical(file, ec).string();
}

void read_set(const json& j, const std::string& file, const std::string& path,
              std::vector<std::pair<std::string, json>>* out) {
  if (!j.is_object()) fail(file, path, "expected an object {\"/json/pointer\": value}");
  for (const auto& [key, value] : j.items()) {
    if (key == internal::kCommentKey) continue;
    parse_pointer(key, file, pointer_child(path, key));
    out->emplace_back(key, value);
  }
}

void read_factors(const json& j, const std::string& file, const std::string& path,
                  std::vector<CampaignFactor>* out) {
  internal::expect_array(j, file, path);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = pointer_child(path, i);
    const ObjectReader r(j[i], file, at, {"path", "seed", "uniform", "choice"});
    CampaignFactor f;
    f.path = r.required_string("path");
    parse_pointer(f.path, file, r.path("path"));
    const int kinds =
        (r.find("seed") ? 1 : 0) + (r.find("uniform") ? 1 : 0) + (r.find("choice") ? 1 : 0);
    if (kinds != 1) fail(file, at, "a factor has exactly one of \"seed\", \"uniform\", \"choice\"");
    if (r.find("seed")) {
      if (!r.boolean("seed", false)) fail(file, r.path("seed"), "must be true");
      f.kind = CampaignFactor::Kind::kSeed;
    } else if (const json* u = r.find("uniform")) {
      f.kind = CampaignFactor::Kind::kUniform;
      if (!u->is_array() || u->size() != 2) {
        fail(file, r.path("uniform"), "expected [lo, hi]");
      }
      const std::string up = r.path("uniform");
      f.lo = internal::read_number((*u)[0], file, pointer_child(up, 0), internal::any_finite());
      f.hi = internal::read_number((*u)[1], file, pointer_child(up, 1), internal::any_finite());
      if (!(f.lo <= f.hi)) {
        fail(file, up,
             "lo must be <= hi, got [" + internal::format_number(f.lo) + ", " +
                 internal::format_number(f.hi) + "]");
      }
    } else {
      f.kind = CampaignFactor::Kind::kChoice;
      const json& c = *r.find("choice");
      if (!c.is_array() || c.empty()) fail(file, r.path("choice"), "expected a non-empty array");
      f.values.assign(c.begin(), c.end());
    }
    out->push_back(std::move(f));
  }
}

/// Applies `value` at `pointer` of the scenario document (see spec.h).
void apply_value(json* doc, const std::string& pointer, const json& value,
                 const std::string& spec_file, const std::string& where,
                 const std::string& scenario_file) {
  const json::json_pointer p(pointer);
  if (!pointer.starts_with("/config/") && !doc->contains(p.parent_pointer())) {
    fail(spec_file, where,
         internal::json_quoted(pointer) + ": the scenario " + scenario_file + " has no " +
             internal::json_quoted(p.parent_pointer().to_string()));
  }
  try {
    (*doc)[p] = value;
  } catch (const json::exception& e) {
    fail(spec_file, where,
         internal::json_quoted(pointer) + " cannot be set in " + scenario_file + ": " + e.what());
  }
}

json factor_value(const CampaignFactor& f, std::uint64_t bits) {
  const double u = static_cast<double>(bits >> 11) * 0x1.0p-53;  // [0, 1)
  switch (f.kind) {
    case CampaignFactor::Kind::kSeed:
      return bits >> 33;
    case CampaignFactor::Kind::kUniform:
      return f.lo + (f.hi - f.lo) * u;
    case CampaignFactor::Kind::kChoice: {
      const std::size_t n = f.values.size();
      return f.values[std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))];
    }
  }
  return nullptr;
}

const CampaignEntry& entry_of(const CampaignSpec& spec, const EpisodeId& id) {
  if (id.entry < 0 || id.entry >= static_cast<int>(spec.entries.size()) || id.index < 0 ||
      id.index >= spec.entries[id.entry].episodes) {
    throw std::out_of_range("episode " + std::to_string(id.entry) + "/" + std::to_string(id.index) +
                            " is not in the campaign");
  }
  return spec.entries[id.entry];
}

}  // namespace

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

int CampaignSpec::total_episodes() const {
  int n = 0;
  for (const CampaignEntry& e : entries) n += e.episodes;
  return n;
}

nlohmann::json CampaignSpec::to_json() const {
  json entries_json = json::array();
  for (const CampaignEntry& e : entries) {
    json set = json::object();
    for (const auto& [k, v] : e.set) set[k] = v;
    json factors = json::array();
    for (const CampaignFactor& f : e.factors) {
      json fj = {{"path", f.path}};
      if (f.kind == CampaignFactor::Kind::kSeed) fj["seed"] = true;
      if (f.kind == CampaignFactor::Kind::kUniform) fj["uniform"] = {f.lo, f.hi};
      if (f.kind == CampaignFactor::Kind::kChoice) fj["choice"] = f.values;
      factors.push_back(fj);
    }
    entries_json.push_back({{"scenario", e.scenario},
                            {"file", e.file},
                            {"label", e.label},
                            {"episodes", e.episodes},
                            {"set", set},
                            {"factors", factors}});
  }
  return {{"name", name}, {"seed", seed}, {"entries", entries_json}};
}

CampaignSpec read_campaign_spec(const std::string& file) {
  const json doc = read_json_file(file);
  const ObjectReader top(doc, file, "",
                         {"$schema", "name", "seed", "episodes", "set", "factors", "scenarios"});
  CampaignSpec spec;
  spec.file = file;
  spec.name = top.required_string("name");
  check_label(spec.name, file, top.path("name"));
  if (const json* s = top.find("seed"))
    spec.seed = internal::read_uint64(*s, file, top.path("seed"));
  const int episodes = internal::read_int(top.require("episodes"), file, top.path("episodes"),
                                          internal::closed_interval(1, 1e6));
  std::vector<std::pair<std::string, json>> set;
  if (const json* s = top.find("set")) read_set(*s, file, top.path("set"), &set);
  std::vector<CampaignFactor> factors;
  if (const json* f = top.find("factors")) read_factors(*f, file, top.path("factors"), &factors);

  const json& scenarios = top.require("scenarios");
  internal::expect_array(scenarios, file, top.path("scenarios"));
  if (scenarios.empty())
    fail(file, top.path("scenarios"), "a campaign needs at least one scenario");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string at = pointer_child(top.path("scenarios"), i);
    const ObjectReader r(scenarios[i], file, at,
                         {"scenario", "label", "episodes", "set", "factors"});
    CampaignEntry e;
    e.scenario = r.required_string("scenario");
    e.file = resolve_scenario_file(e.scenario, file, r.path("scenario"));
    e.label = r.string("label", fs::path(e.file).stem().string());
    check_label(e.label, file, r.find("label") ? r.path("label") : r.path("scenario"));
    if (!labels.insert(e.label).second) {
      fail(file, at,
           "label " + internal::json_quoted(e.label) +
               " appears twice (give the entries distinct \"label\"s)");
    }
    e.episodes = episodes;
    if (const json* n = r.find("episodes")) {
      e.episodes =
          internal::read_int(*n, file, r.path("episodes"), internal::closed_interval(1, 1e6));
    }
    e.set = set;
    if (const json* s = r.find("set")) read_set(*s, file, r.path("set"), &e.set);
    e.factors = factors;
    if (const json* f = r.find("factors")) read_factors(*f, file, r.path("factors"), &e.factors);
    spec.entries.push_back(std::move(e));
  }
  if (spec.total_episodes() > 10'000'000) {
    fail(file, top.path("episodes"), "more than 10,000,000 episodes in one campaign");
  }
  // Every entry once, with its first episode's values: errors before anything runs.
  for (int i = 0; i < static_cast<int>(spec.entries.size()); ++i) {
    episode_scenario(spec, {i, 0, 0});
  }
  return spec;
}

std::vector<EpisodeId> all_episodes(const CampaignSpec& spec) {
  std::vector<EpisodeId> out;
  int global = 0;
  for (int i = 0; i < static_cast<int>(spec.entries.size()); ++i) {
    for (int e = 0; e < spec.entries[i].episodes; ++e) out.push_back({i, e, global++});
  }
  return out;
}

nlohmann::json episode_factors(const CampaignSpec& spec, const EpisodeId& id) {
  const CampaignEntry& entry = entry_of(spec, id);
  json out = json::object();
  for (int f = 0; f < static_cast<int>(entry.factors.size()); ++f) {
    out[entry.factors[f].path] =
        factor_value(entry.factors[f], episode_bits(spec.seed, entry.label, id.index, f));
  }
  return out;
}

Scenario episode_scenario(const CampaignSpec& spec, const EpisodeId& id) {
  const CampaignEntry& entry = entry_of(spec, id);
  const std::string where = "/scenarios/" + std::to_string(id.entry);
  json doc = read_json_file(entry.file);
  // The defaults.json beside the scenario, else the built-in defaults (as load_scenario).
  const fs::path defaults_path = fs::path(entry.file).parent_path() / "defaults.json";
  std::error_code ec;
  const bool defaults_file = fs::exists(defaults_path, ec);
  const json defaults = defaults_file ? read_json_file(defaults_path.string())
                                      : json{{"config", config_to_json(RunConfig{})}};

  // What the spec applies, in order (a later value on the same path wins), and
  // where in the spec each comes from (for errors).
  std::vector<std::tuple<std::string, json, std::string>> values;
  const bool budget_key = defaults.contains(json::json_pointer(kBudgetModePath));
  bool budget_set = false;
  for (const auto& [k, v] : entry.set) {
    values.emplace_back(k, v, where);
    budget_set = budget_set || k == kBudgetModePath;
  }
  const json factor_values = episode_factors(spec, id);
  for (const CampaignFactor& f : entry.factors) {
    values.emplace_back(f.path, factor_values[f.path], where);
    budget_set = budget_set || f.path == kBudgetModePath;
  }
  if (budget_key && !budget_set) values.emplace_back(kBudgetModePath, "iterations", where);
  for (const auto& [k, v, from] : values) apply_value(&doc, k, v, spec.file, from, entry.file);
  try {
    return scenario_from_json(doc, defaults, entry.file,
                              defaults_file ? defaults_path.string() : kBuiltInDefaults);
  } catch (const ScenarioError& e) {
    std::string cause;
    for (const auto& [k, v, from] : values) {
      if (e.path == k || e.path.starts_with(k + "/")) {
        cause = " (the campaign sets " + k + " = " + v.dump() + ")";
      }
    }
    fail(spec.file, where,
         "episode " + std::to_string(id.index) + " of " + internal::json_quoted(entry.label) +
             ": " + e.what() + cause);
  }
}

}  // namespace dtmpc
