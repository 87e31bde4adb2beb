#pragma once
// One closed-loop run of the report: the scenario as loaded with the report's
// overrides, the equivalent `dtmpc run` command, the result, and the replans
// that took longer than the scenario's own real-time budget. Runner loads
// (prepare) and runs (execute) them with progress lines.

#include <string>
#include <vector>

#include "dtmpc/results/generate_report.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc::results {

/// One closed-loop run of the report, by scenario name and --set overrides.
struct RunSpec {
  std::string scenario;
  std::vector<std::string> overrides;  ///< "key=value" (plain strings need no quotes)
};

struct RunRecord {
  RunSpec spec;
  std::string command;  ///< the equivalent `dtmpc run ...`
  Scenario scenario;
  RunResult result;
  double wall_time_s = 0.0;
  /// The scenario's own solver.time_budget_s (before the report's override)
  /// and the replans that took longer than it.
  double realtime_budget_s = 0.0;
  int over_realtime_budget = 0;
};

class Runner {
 public:
  Runner(const ReportOptions& options, const ReportProgress& progress, int total)
      : options_(options), progress_(progress), total_(total) {}

  /// Loads the scenario of `spec` with the report's overrides (quick

  /// Loads the scenario of `spec` with the report's overrides (quick
  /// duration, time budget, budget mode).
  RunRecord prepare(const RunSpec& spec) const;

  /// Runs a prepared record in closed loop.
  void execute(RunRecord& r);

 private:
  const ReportOptions& options_;
  const ReportProgress& progress_;
  int total_ = 0;
  int index_ = 0;
};

bool is_conventional(const RunRecord& r);
/// "DT-MPC" or "conventional".
std::string planner_label(const RunRecord& r);
/// The planner's colour in every figure.
std::string planner_color(const RunRecord& r);
/// Executed speed over time, starting with the initial state at t = 0.
void speed_over_time(const RunRecord& r, std::vector<double>* t, std::vector<double>* v);
/// Largest executed speed, the initial one included [m/s].
double max_speed(const RunRecord& r);
/// Simulated duration [s].
double duration_of(const RunRecord& r);
/// The runs' commands for a caption: "`a`, `b` and `c`".
std::string run_list(const std::vector<const RunRecord*>& runs);

}  // namespace dtmpc::results
