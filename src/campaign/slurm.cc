#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dtmpc/campaign/executor.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace dtmpc {

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string sbatch_array_script(const std::string& job_name, const std::string& description,
                                int tasks, const std::string& directory, const SlurmOptions& o,
                                const std::string& command) {
  const std::string log_dir = (std::filesystem::path(directory) / "slurm").string();
  std::ostringstream s;
  s << "#!/bin/sh\n"
    << "# " << description << "\n"
    << "#SBATCH --job-name=" << job_name << "\n"
    << "#SBATCH --array=0-" << tasks - 1 << "\n"
    << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << log_dir << "/%A_%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time_limit.empty()) s << "#SBATCH --time=" << o.time_limit << "\n";
  s << "exec " << command << "\n";
  return s.str();
}

std::string sbatch_script(const CampaignSpec& spec, const std::string& spec_file,
                          const std::string& directory, const SlurmOptions& o) {
  const int chunks = chunk_count(spec, o.chunk_size);
  std::ostringstream d;
  d << "dtmpc campaign " << spec.name << ": " << spec.total_episodes() << " episodes in " << chunks
    << " array tasks of up to " << o.chunk_size << ".\n"
    << "# Submit with: sbatch "
    << shell_quoted((std::filesystem::path(directory) / "campaign.sbatch").string())
    << "\n# A task runs only the missing episodes of its chunk, so resubmitting resumes.";
  std::ostringstream c;
  c << shell_quoted(o.dtmpc_program) << " campaign " << shell_quoted(spec_file) << " --out "
    << shell_quoted(directory) << " --chunk \"$SLURM_ARRAY_TASK_ID\" --chunk-size " << o.chunk_size
    << " --jobs 1";
  return sbatch_array_script("dtmpc-" + spec.name, d.str(), chunks, directory, o, c.str());
}

int submit_and_wait(const std::string& script_file, std::ostream* progress) {
  std::vector<std::string> args = {"sbatch", "--parsable", "--wait", script_file};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (progress) *progress << "  sbatch --parsable --wait " << script_file << "\n" << std::flush;
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "sbatch", nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    throw std::runtime_error(std::string("cannot run sbatch (is Slurm installed and on PATH?): ") +
                             std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

}  // namespace dtmpc
