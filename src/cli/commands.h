#pragma once
// The dtmpc subcommands. Each takes the full argv and the index of its first
// own argument and returns the process exit code:
//   0 success, 1 the job ran but failed (e.g. a behaviour check), 2 bad input
//   (usage, scenario or configuration error), 3 not available in this build.

namespace dtmpc::cli {

int run_command(int argc, char** argv, int first);
int import_commonroad_command(int argc, char** argv, int first);
int compare_command(int argc, char** argv, int first);
int bench_command(int argc, char** argv, int first);
int report_command(int argc, char** argv, int first);
int sweep_command(int argc, char** argv, int first);
int sensitivity_command(int argc, char** argv, int first);
int serve_command(int argc, char** argv, int first);
int node_command(int argc, char** argv, int first);
int sim_command(int argc, char** argv, int first);
int campaign_command(int argc, char** argv, int first);
int commonroad_benchmark_command(int argc, char** argv, int first);

}  // namespace dtmpc::cli
