#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>

#include "dtmpc/campaign/executor.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace dtmpc {

namespace {

using Clock = std::chrono::steady_clock;

std::string duration_text(double s) {
  char buf[32];
  if (s < 120.0)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200.0)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60.0);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600.0);
  return buf;
}

/// The worker: one episode, its record, exit. Never returns.
[[noreturn]] void run_worker(const CampaignSpec& spec, const CampaignStore& store,
                             const EpisodeId& id, pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(3);  // the parent died before prctl
  int code = 0;
  try {
    const nlohmann::json record = run_episode(spec, id);
    store.write(id, record);
    code = record.value("status", "") == "ok" ? 0 : 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtmpc campaign: worker for %s/%d: %s\n",
                 spec.entries[id.entry].label.c_str(), id.index, e.what());
    code = 1;
  }
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace

LocalRunReport run_episodes_locally(const CampaignSpec& spec, const CampaignStore& store,
                                    const std::vector<EpisodeId>& episodes, int jobs,
                                    std::ostream* progress) {
  LocalRunReport report;
  const int total = static_cast<int>(episodes.size());
  if (total == 0) return report;
  jobs = std::max(1, jobs);
  const bool tty = progress && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_line = t0;
  int last_percent = -1;
  std::map<pid_t, EpisodeId> running;
  std::size_t next = 0;
  int ended = 0;
  std::fflush(nullptr);
  const pid_t self = getpid();
  while (next < episodes.size() || !running.empty()) {
    while (next < episodes.size() && static_cast<int>(running.size()) < jobs) {
      const pid_t pid = fork();
      if (pid < 0) {
        if (running.empty()) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
        break;  // retry after a worker ends
      }
      if (pid == 0) run_worker(spec, store, episodes[next], self);
      running.emplace(pid, episodes[next++]);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const EpisodeId id = it->second;
    running.erase(it);
    ++ended;
    const std::string name = spec.entries[id.entry].label + "/" + std::to_string(id.index);
    const bool exited = WIFEXITED(status);
    const int code = exited ? WEXITSTATUS(status) : -1;
    if (exited && (code == 0 || code == 4) && store.done(id)) {
      ++report.finished;
      if (code == 4) {
        ++report.errors;
        if (progress) {
          *progress << (tty ? "\n" : "") << "  " << name
                    << ": error: " << store.read(id).value("error", "?") << "\n";
        }
      }
    } else {
      const std::string why = exited ? "exited with status " + std::to_string(code)
                                     : std::string("killed by signal ") +
                                           std::to_string(WTERMSIG(status)) + " (" +
                                           strsignal(WTERMSIG(status)) + ")";
      report.crashed.push_back(name + ": worker " + why);
      if (progress) *progress << (tty ? "\n" : "") << "  " << name << ": worker " << why << "\n";
    }
    if (!progress) continue;
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    const int percent = 100 * ended / total;
    if (!tty && ended < total && percent / 5 == last_percent / 5 &&
        std::chrono::duration<double>(now - last_line).count() < 30.0) {
      continue;
    }
    last_percent = percent;
    last_line = now;
    const int width = 30, filled = width * ended / total;
    const double eta = elapsed / ended * (total - ended);
    *progress << (tty ? "\r" : "") << "  [" << std::string(filled, '#')
              << std::string(width - filled, '.') << "] " << ended << "/" << total << " " << percent
              << " %, " << duration_text(elapsed) << " elapsed"
              << (ended < total ? ", ETA " + duration_text(eta) : std::string()) << "   "
              << (tty && ended < total ? "" : "\n") << std::flush;
  }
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
