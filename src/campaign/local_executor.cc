#include <cstdio>

#include "dtmpc/campaign/executor.h"
#include "dtmpc/campaign/worker_pool.h"

namespace dtmpc {

LocalRunReport run_episodes_locally(const CampaignSpec& spec, const CampaignStore& store,
                                    const std::vector<EpisodeId>& episodes, int jobs,
                                    std::ostream* progress) {
  LocalRunReport report;
  // The worker: one episode, its record; exit status 0 (ok) or 4 (an error
  // record).
  auto job = [&](std::size_t i) {
    const EpisodeId& id = episodes[i];
    try {
      const nlohmann::json record = run_episode(spec, id);
      store.write(id, record);
      return record.value("status", "") == "ok" ? 0 : 4;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dtmpc campaign: worker for %s/%d: %s\n",
                   spec.entries[id.entry].label.c_str(), id.index, e.what());
      return 1;
    }
  };
  auto on_end = [&](std::size_t i, const WorkerEnd& end) -> std::string {
    const EpisodeId& id = episodes[i];
    const std::string name = spec.entries[id.entry].label + "/" + std::to_string(id.index);
    const bool exited = end.kind == WorkerEnd::Kind::kExited;
    if (exited && (end.code == 0 || end.code == 4) && store.done(id)) {
      ++report.finished;
      if (end.code == 4) {
        ++report.errors;
        return "  " + name + ": error: " + store.read(id).value("error", "?") + "\n";
      }
      return "";
    }
    report.crashed.push_back(name + ": worker " + end.text());
    return "  " + name + ": worker " + end.text() + "\n";
  };
  WorkerPoolOptions options;
  options.jobs = jobs;
  options.progress = progress;
  run_in_workers(episodes.size(), job, on_end, options);
  return report;
}

std::vector<EpisodeId> chunk_episodes(const CampaignSpec& spec, int chunk, int chunk_size) {
  const std::vector<EpisodeId> all = all_episodes(spec);
  std::vector<EpisodeId> out;
  for (const EpisodeId& id : all) {
    if (id.global / chunk_size == chunk) out.push_back(id);
  }
  return out;
}

int chunk_count(const CampaignSpec& spec, int chunk_size) {
  return (spec.total_episodes() + chunk_size - 1) / chunk_size;
}

}  // namespace dtmpc
