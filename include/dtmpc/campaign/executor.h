#pragma once
// Executors of a campaign's episodes. Every executor runs episodes with
// run_episode() and writes each record as the episode ends (CampaignStore),
// so they are interchangeable and resumable: the same spec gives the same
// records whichever ran them.
//
// Local: worker processes on this machine (campaign/worker_pool.h), one
// forked process per episode, at most `jobs` at a time. A worker that
// crashes (a signal, a non-zero exit) leaves its episode without a record, is
// reported, and the others go on; a rerun retries it. Workers die with the
// parent (PR_SET_PDEATHSIG).
//
// Slurm: the episodes as a job array, chunked so one array task runs
// `chunk_size` consecutive episodes (global numbering of all_episodes()):
// task i runs `dtmpc campaign SPEC --out DIR --chunk i --chunk-size S`,
// which runs the chunk's missing episodes with one worker. A task that fails
// or is preempted leaves its unfinished episodes missing; submitting again
// runs only those.

#include <ostream>
#include <string>
#include <vector>

#include "dtmpc/campaign/spec.h"
#include "dtmpc/campaign/store.h"

namespace dtmpc {

struct LocalRunReport {
  int finished = 0;                  ///< episodes with a record written now
  int errors = 0;                    ///< of those, records with status "error"
  std::vector<std::string> crashed;  ///< "label/index: reason" of workers that died
};

/// Runs `episodes` in up to `jobs` (>= 1) worker processes; progress (a bar
/// with the count, elapsed time and ETA, and every failure) goes to
/// `progress` if not null.
LocalRunReport run_episodes_locally(const CampaignSpec& spec, const CampaignStore& store,
                                    const std::vector<EpisodeId>& episodes, int jobs,
                                    std::ostream* progress);

/// Episodes of chunk `chunk` (0-based) of size `chunk_size` in global order.
std::vector<EpisodeId> chunk_episodes(const CampaignSpec& spec, int chunk, int chunk_size);
int chunk_count(const CampaignSpec& spec, int chunk_size);

struct SlurmOptions {
  int chunk_size = 8;         ///< episodes per array task
  std::string partition;      ///< --partition, if not empty
  std::string time_limit;     ///< --time (e.g. "01:00:00"), if not empty
  std::string dtmpc_program;  ///< absolute path of the dtmpc executable the tasks run
};

/// `s` quoted for a POSIX shell.
std::string shell_quoted(const std::string& s);

/// An sbatch script of `tasks` array tasks: each runs `command` (a shell
/// command line, which reads its task number from "$SLURM_ARRAY_TASK_ID"),
/// its output in DIRECTORY/slurm/; `description` opens the script as a
/// comment (later lines of it must start with "# ").
std::string sbatch_array_script(const std::string& job_name, const std::string& description,
                                int tasks, const std::string& directory,
                                const SlurmOptions& options, const std::string& command);

/// The sbatch script of the campaign (`spec_file` and `directory` as the
/// tasks will see them: absolute paths on a shared file system).
std::string sbatch_script(const CampaignSpec& spec, const std::string& spec_file,
                          const std::string& directory, const SlurmOptions& options);

/// Submits `script_file` with `sbatch --parsable --wait` and waits for the
/// whole array; returns sbatch's exit status (non-zero when a task failed).
/// Throws std::runtime_error if sbatch cannot be started.
int submit_and_wait(const std::string& script_file, std::ostream* progress);

}  // namespace dtmpc
