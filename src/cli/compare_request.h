#pragma once
// dtmpc compare, step 1: the command line read into what to compare. Every
// check that can fail runs here, before minutes of solving.

#include <optional>
#include <string>
#include <vector>

#include "dtmpc/scenario/scenario.h"

#include "args.h"

namespace dtmpc::cli {

/// What `dtmpc compare` solves and where it writes.
struct CompareRequest {
  /// The configured scenario (--set and the run shortcuts applied, --duration
  /// as loop.duration_s).
  Scenario scenario;
  /// Registered and available backends (solvers/backend_registry.h), in the
  /// order given.
  std::vector<std::string> backends;
  /// Single-instance horizons N, ascending and distinct, each a valid
  /// ocp.num_steps.
  std::vector<int> horizons;
  double instance_budget_s = 10.0;  ///< time budget of each single-instance solve [s]
  /// Violation above which an accepted closed-loop plan makes the run unsafe
  /// (evaluator units, as solver.constraint_tolerance).
  double tolerance = 0.0;
  bool closed_loop = true;
  /// --json FILE; its directory exists.
  std::optional<std::string> json_path;
  std::string command_line;  ///< argv joined by spaces, for the JSON record
};

/// Declares the options of `dtmpc compare` (the run options included).
void add_compare_options(ArgParser& p);

/// Reads a parsed `p` into a request. Throws UsageError naming the option
/// and the reason (unknown or unavailable backend, bad number, an empty
/// list, a horizon the OCP rejects, a --json directory that does not exist),
/// and the scenario loader's errors for the scenario and --set.
CompareRequest read_compare_request(const ArgParser& p, int argc, char** argv);

}  // namespace dtmpc::cli
