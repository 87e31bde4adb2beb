#pragma once
// Independent jobs in forked worker processes on this machine, at most
// `jobs` at a time, with a progress bar (count, elapsed time, ETA): the
// executor of campaigns (campaign/executor.h) and of the CommonRoad
// benchmark (eval/commonroad_benchmark.h).
//
// A job runs in its own process (fork; the worker dies with the parent,
// PR_SET_PDEATHSIG) and reports through its exit code and whatever it writes
// itself (atomically, so a job is either complete on disk or absent). A job
// that crashes (a signal, an unexpected exit code) takes nothing else down:
// the parent learns how it ended and goes on. With a time limit a job still
// running after it is killed (SIGALRM, armed in the worker) and reported as
// timed out: a hang is a status, never a stuck run.

#include <cstddef>
#include <functional>
#include <ostream>
#include <string>

namespace dtmpc {

/// How a worker ended.
struct WorkerEnd {
  enum class Kind { kExited, kSignalled, kTimedOut };
  Kind kind = Kind::kExited;
  int code = 0;    ///< kExited: the exit status
  int signal = 0;  ///< kSignalled: the signal
  double wall_s = 0.0;
  /// "exited with status 3", "killed by signal 11 (Segmentation fault)",
  /// "timed out after 600 s".
  std::string text() const;
};

struct WorkerPoolOptions {
  int jobs = 1;                      ///< at most this many workers at a time (>= 1)
  double timeout_s = 0.0;            ///< per job, whole seconds (rounded up); 0 = none
  std::ostream* progress = nullptr;  ///< the bar; nullptr = quiet
};

/// Runs jobs 0 .. count - 1: job(i) in a worker process, whose return value
/// is its exit status (an exception in it is exit status 1, its message on
/// standard error); then on_end(i, end) in this process, which records the
/// outcome and returns lines to print before the bar's next line ("" for
/// none). Throws std::runtime_error if no worker can be forked at all.
void run_in_workers(std::size_t count, const std::function<int(std::size_t)>& job,
                    const std::function<std::string(std::size_t, const WorkerEnd&)>& on_end,
                    const WorkerPoolOptions& options);

/// "45 s", "3.2 min", "1.5 h".
std::string duration_text(double seconds);

}  // namespace dtmpc
