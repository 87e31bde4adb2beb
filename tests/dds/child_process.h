#pragma once
// A child process for the tests that run `dtmpc node` and `dtmpc sim --dds` as separate
// processes: started with posix_spawn (inheriting the environment, so CYCLONEDDS_URI reaches
// it), output to a file, and always stopped by its pid — SIGTERM, then SIGKILL after a grace
// period — when the object goes, so no process outlives its test.

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace dtmpc::dds::testing {

class ChildProcess {
 public:
  /// Starts argv[0] with `argv`; stdout and stderr go to `output_file`.
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_file)
      : output_file_(output_file) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() { stop(); }

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

  /// Waits up to `timeout` for the process to exit; its exit status (128 + signal when killed by
  /// one), or nullopt while it still runs.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    if (status_) return status_;
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int st = 0;
      const pid_t r = waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return status_;
      }
      if (r < 0 || std::chrono::steady_clock::now() >= end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  /// Sends `signal` to the process (by its pid).
  void signal(int sig) {
    if (pid_ > 0 && !status_) ::kill(pid_, sig);
  }
  /// SIGTERM, then SIGKILL when it has not exited within 5 s; returns the exit status.
  int stop() {
    if (pid_ <= 0) return -1;
    if (!status_) {
      signal(SIGTERM);
      if (!wait(std::chrono::seconds(5))) {
        signal(SIGKILL);
        wait(std::chrono::seconds(5));
      }
    }
    return status_.value_or(-1);
  }
  std::string output() const {
    std::ifstream in(output_file_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string output_file_;
};

}  // namespace dtmpc::dds::testing
