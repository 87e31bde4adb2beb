// Jobs in forked worker processes (campaign/worker_pool.h).

#include "dtmpc/campaign/worker_pool.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace dtmpc {

namespace {

using Clock = std::chrono::steady_clock;

/// The worker: one job, exit. Never returns.
[[noreturn]] void run_worker(const std::function<int(std::size_t)>& job, std::size_t i,
                             pid_t parent, unsigned timeout_s) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(3);  // the parent died before prctl
  if (timeout_s > 0) {
    std::signal(SIGALRM, SIG_DFL);
    alarm(timeout_s);
  }
  int code = 0;
  try {
    code = job(i);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "worker %zu: %s\n", i, e.what());
    code = 1;
  } catch (...) {
    std::fprintf(stderr, "worker %zu: unknown exception\n", i);
    code = 1;
  }
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace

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

std::string WorkerEnd::text() const {
  switch (kind) {
    case Kind::kExited:
      return "exited with status " + std::to_string(code);
    case Kind::kSignalled:
      return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    case Kind::kTimedOut:
      return "timed out after " + duration_text(wall_s);
  }
  return "?";
}

void run_in_workers(std::size_t count, const std::function<int(std::size_t)>& job,
                    const std::function<std::string(std::size_t, const WorkerEnd&)>& on_end,
                    const WorkerPoolOptions& options) {
  if (count == 0) return;
  const int jobs = std::max(1, options.jobs);
  const unsigned timeout =
      options.timeout_s > 0.0 ? static_cast<unsigned>(std::ceil(options.timeout_s)) : 0u;
  std::ostream* progress = options.progress;
  const bool tty = progress && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_line = t0;
  int last_percent = -1;
  struct Running {
    std::size_t index;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  std::size_t ended = 0;
  std::fflush(nullptr);
  if (progress) progress->flush();
  const pid_t self = getpid();
  while (next < count || !running.empty()) {
    while (next < count && static_cast<int>(running.size()) < jobs) {
      const pid_t pid = fork();
      if (pid < 0) {
        if (running.empty()) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
        break;  // retry after a worker ends
      }
      if (pid == 0) run_worker(job, next, self, timeout);
      running.emplace(pid, Running{next++, Clock::now()});
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    ++ended;
    WorkerEnd end;
    end.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
    if (WIFEXITED(status)) {
      end.code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      end.signal = WTERMSIG(status);
      end.kind = timeout > 0 && end.signal == SIGALRM ? WorkerEnd::Kind::kTimedOut
                                                      : WorkerEnd::Kind::kSignalled;
    }
    const std::string message = on_end(r.index, end);
    if (!progress) continue;
    if (!message.empty()) *progress << (tty ? "\n" : "") << message << std::flush;
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    const int percent = static_cast<int>(100 * ended / count);
    if (!tty && ended < count && percent / 5 == last_percent / 5 &&
        std::chrono::duration<double>(now - last_line).count() < 30.0) {
      continue;
    }
    last_percent = percent;
    last_line = now;
    const int width = 30, filled = static_cast<int>(width * ended / count);
    const double eta = elapsed / static_cast<double>(ended) * static_cast<double>(count - ended);
    *progress << (tty ? "\r" : "") << "  [" << std::string(filled, '#')
              << std::string(width - filled, '.') << "] " << ended << "/" << count << " " << percent
              << " %, " << duration_text(elapsed) << " elapsed"
              << (ended < count ? ", ETA " + duration_text(eta) : std::string()) << "   "
              << (tty && ended < count ? "" : "\n") << std::flush;
  }
}

}  // namespace dtmpc
