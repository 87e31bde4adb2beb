#pragma once
// A campaign's output directory, the only state a campaign has:
//   DIR/campaign.json                 the normalized spec (CampaignSpec::to_json)
//   DIR/episodes/<label>/<NNNNNN>.json one record per finished episode
//   DIR/summary.json, DIR/summary.md  the aggregate (campaign/summary.h)
// Every file is written atomically (io/atomic_file.h), so an episode is
// either complete on disk or absent: a campaign killed at any point resumes
// by running exactly the episodes whose record is missing. A directory
// holding a different campaign is refused rather than mixed.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/campaign/spec.h"

namespace dtmpc {

class CampaignStore {
 public:
  /// Opens `directory` for `spec`: creates it (and campaign.json) if new;
  /// throws std::runtime_error if it records another campaign.
  CampaignStore(std::string directory, const CampaignSpec& spec);

  const std::string& directory() const { return directory_; }
  std::string episode_path(const EpisodeId& id) const;
  bool done(const EpisodeId& id) const;
  /// Episodes of `ids` without a record.
  std::vector<EpisodeId> missing(const std::vector<EpisodeId>& ids) const;
  /// The record of a finished episode; throws std::runtime_error naming the
  /// file if it cannot be read.
  nlohmann::json read(const EpisodeId& id) const;
  void write(const EpisodeId& id, const nlohmann::json& record) const;

 private:
  std::string directory_;
  const CampaignSpec& spec_;
};

/// Runs one episode in this process: builds its scenario, runs the closed
/// loop, audits it. Returns its record {"label", "scenario", "episode",
/// "factors", "status": "ok" | "error", "error" (status error), "audit"
/// (status ok), "wall_s"}; an exception (an unusable factor value, a planner
/// error) becomes status "error" with its message, never a crash.
nlohmann::json run_episode(const CampaignSpec& spec, const EpisodeId& id);

/// `dtmpc campaign --status`: per label done / total and errors, from the
/// directory alone. Throws std::runtime_error if it is not a campaign directory.
struct CampaignStatus {
  struct Entry {
    std::string label;
    int episodes = 0;
    int done = 0;
    int errors = 0;
  };
  std::string name;
  std::vector<Entry> entries;
};
CampaignStatus read_campaign_status(const std::string& directory);

}  // namespace dtmpc
