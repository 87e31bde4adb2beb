#pragma once
// The backend comparison (`dtmpc compare`): the solver backends on one scenario. Single
// instances of the first replan (the same OcpProblem and cold initial guess for every backend,
// also for several horizons N, with a generous time budget) and closed-loop runs with the
// configured budget, every answer judged by the shared evaluator (evaluate_plan), never by a
// backend's own report. A run is safe when it has no collision and every accepted plan violates
// no constraint by more than the tolerance. Progress goes to stderr: a full comparison takes
// minutes. The results as tables: eval/compare_tables.h; as JSON: eval/compare_json.h.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dtmpc/planner/planner.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

/// What a comparison solves (read from the command line by `dtmpc compare`, which checks every
/// field before minutes of solving).
struct CompareRequest {
  /// The configured scenario (overrides applied, the closed-loop duration as
  /// loop.duration_s).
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
  /// Where the JSON record goes (its directory exists), if anywhere.
  std::optional<std::string> json_path;
  std::string command_line;  ///< argv joined by spaces, for the JSON record
};

/// One backend's solve of the first replan at one horizon.
struct InstanceResult {
  std::string backend;
  int num_steps = 0;  ///< horizon N
  PlannerStep step;   ///< summary (backend), evaluation (evaluator), acceptance
  int num_variables = 0;
  int num_constraints = 0;
};

/// One backend at one horizon, for the growth table.
struct GrowthPoint {
  int num_steps = 0;
  int num_variables = 0;
  double time_ms = 0.0;
  double ms_per_iteration = std::numeric_limits<double>::infinity();  ///< inf: no iteration
  bool usable = false;
  std::string status;
};

/// One backend's single-instance solves over the horizons, smallest N first.
struct GrowthRow {
  std::string backend;
  std::vector<GrowthPoint> points;
  /// p of t ~ N^p between the smallest and largest N when both solves are
  /// usable, else inf.
  double exponent_time = std::numeric_limits<double>::infinity();
  /// The same for the time per iteration (whatever the status).
  double exponent_per_iteration = std::numeric_limits<double>::infinity();
};

/// One backend's closed-loop run at the configured budget.
struct LoopResult {
  std::string backend;
  RunSummary summary;
  double cost_median = 0.0;    ///< evaluator cost of the accepted plans (inf: none)
  double max_violation = 0.0;  ///< evaluator, over the accepted plans (inf: none)
  int accepted_over_tolerance = 0;
  int accepted = 0;
  bool safe = false;  ///< no collision and no accepted plan above the tolerance
  double wall_s = 0.0;
};

struct CompareResults {
  std::vector<InstanceResult> instances;  ///< horizon-major, backends in request order
  std::vector<GrowthRow> growth;          ///< one per backend; empty for < 2 horizons
  std::vector<LoopResult> loops;          ///< one per backend; empty without closed loop
};

/// The first replan of `scenario` solved by `backend` (same perception, state
/// and cold initial guess for every backend: nothing before it depends on a
/// solver).
InstanceResult solve_first_replan(const Scenario& scenario, const std::string& backend);

/// `instances` regrouped per backend over `horizons`, with the growth
/// exponents log(t_b / t_a) / log(N_b / N_a).
std::vector<GrowthRow> growth_rows(const std::vector<InstanceResult>& instances,
                                   const std::vector<std::string>& backends,
                                   const std::vector<int>& horizons);

/// The closed loop of `scenario` with `backend`; accepted plans above
/// `tolerance` make it unsafe.
LoopResult run_compare_loop(const Scenario& scenario, const std::string& backend, double tolerance);

/// Every solve of `request`, with progress on stderr.
CompareResults run_comparison(const CompareRequest& request);

}  // namespace dtmpc
