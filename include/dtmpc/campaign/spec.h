#pragma once
// A risk-audit campaign (docs/campaigns.md): scenarios, seeded randomized
// factors and an episode count. Episodes are independent closed-loop runs;
// episode e of scenario entry i is fully determined by the spec (its factor
// values come from a counter-based generator keyed by the campaign seed, the
// entry's label, e and the factor's position), so any executor — local
// worker processes, a Slurm array task, a resumed run — produces the same
// episode from the same spec.
//
// Spec file (strict: unknown keys are errors, as in the scenario loader):
//   {
//     "name": "smoke",                  campaign name (labels, sbatch job name)
//     "seed": 7,                        campaign seed (unsigned integer)
//     "episodes": 12,                   episodes per scenario entry (>= 1)
//     "set": {"/duration_s": 2.0},      fixed values for every entry
//     "factors": [ FACTOR, ... ],       randomized values for every entry
//     "scenarios": [
//       {"scenario": "phantom_cleared", "label": "pc", "episodes": 12,
//        "set": {...}, "factors": [...]}     (all but "scenario" optional)
//     ]
//   }
// A value's key is a JSON pointer into the scenario document:
// "/ego/speed_mps", "/agents/0/resolved_at_s", "/config/sensor/seed".
// Pointers under /config may name keys the scenario file does not set (they
// come from defaults.json); elsewhere the parent must exist. The scenario
// loader checks the result, so a typo or an out-of-range value is an error
// naming the campaign file and the factor.
// FACTOR is one of
//   {"path": P, "seed": true}                a fresh 31-bit integer per episode
//   {"path": P, "uniform": [lo, hi]}         a real number in [lo, hi]
//   {"path": P, "choice": [v1, v2, ...]}     one of the JSON values
// Entry factors follow the campaign's (a later factor on the same path wins).
//
// Unless the spec sets it, every episode runs with
// /config/solver/budget_mode = "iterations" when the configuration has that
// key (a solve's time budget counted in iterations, so results do not depend
// on the machine's load: campaigns must reproduce across executors).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

struct CampaignFactor {
  enum class Kind { kSeed, kUniform, kChoice };
  std::string path;  ///< JSON pointer into the scenario document
  Kind kind = Kind::kSeed;
  double lo = 0.0, hi = 0.0;           ///< kUniform
  std::vector<nlohmann::json> values;  ///< kChoice
};

struct CampaignEntry {
  std::string scenario;  ///< as written: a scenario name or a path
  std::string file;      ///< the resolved scenario file
  std::string label;     ///< unique in the campaign (default: the scenario name)
  int episodes = 0;
  std::vector<std::pair<std::string, nlohmann::json>> set;  ///< campaign's, then the entry's
  std::vector<CampaignFactor> factors;                      ///< campaign's, then the entry's
};

struct CampaignSpec {
  std::string file;  ///< the spec file it was read from
  std::string name;
  std::uint64_t seed = 1;
  std::vector<CampaignEntry> entries;

  int total_episodes() const;
  /// The spec as a normalized document (resolved scenario files, merged sets
  /// and factors per entry): what a campaign directory records, compared on
  /// resume.
  nlohmann::json to_json() const;
};

/// One episode: (entry, index) and its global number in [0, total_episodes):
/// entries in order, episodes within an entry in order.
struct EpisodeId {
  int entry = 0;
  int index = 0;
  int global = 0;
};

/// Reads and checks a spec file; every scenario is loaded once with the
/// factors' first values so errors surface before anything runs. Throws
/// ScenarioError "<file>: <pointer>: <reason>".
CampaignSpec read_campaign_spec(const std::string& file);

/// The spec from its normalized document (CampaignSpec::to_json), e.g. the
/// one a campaign directory records; `label` names the source in errors.
CampaignSpec campaign_spec_from_json(const nlohmann::json& doc, const std::string& label);

std::vector<EpisodeId> all_episodes(const CampaignSpec& spec);

/// The factor values of an episode: {path: value}, in factor order.
nlohmann::json episode_factors(const CampaignSpec& spec, const EpisodeId& id);

/// The episode's scenario: the entry's scenario document with its fixed
/// values and the episode's factor values applied, over the defaults.json
/// next to it (the built-in defaults without one, as load_scenario). Throws ScenarioError naming
/// the campaign file and the value's path when a value does not fit.
Scenario episode_scenario(const CampaignSpec& spec, const EpisodeId& id);

/// splitmix64, the counter-based generator of the factor values.
std::uint64_t splitmix64(std::uint64_t x);

}  // namespace dtmpc
