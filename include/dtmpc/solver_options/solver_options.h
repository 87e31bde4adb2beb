#pragma once
// The settings every solver backend understands (config key "solver"). Plain
// data: run configurations (scenario/config.h) embed it without the solver
// interface (solvers/solver.h). Backend-specific settings are in
// ipopt_options.h and backend_options.h.

#include <string>
#include <string_view>

namespace dtmpc {

/// How a solve's time budget is measured (SolverOptions::budget_mode).
enum class BudgetMode {
  /// Wall-clock seconds: the real-time mode. The same problem may end
  /// differently on a slower or busier machine.
  kWallClock,
  /// An iteration budget stands for the time budget and no clock is read,
  /// so a solve, and a closed-loop run, has the same outcome on any machine
  /// under any load (tests, CI, campaigns).
  kIterations,
};
std::string_view to_string(BudgetMode mode);          ///< "wall_clock" | "iterations"
BudgetMode parse_budget_mode(std::string_view name);  ///< throws std::invalid_argument

struct SolverOptions {
  /// Budget per solve [s]; when it is spent the backend stops and reports
  /// kTimeLimit. <= 0 means the solve fails immediately with kTimeLimit. In
  /// kIterations mode it is converted into iteration_budget() iterations.
  double time_budget_s = 0.2;
  BudgetMode budget_mode = BudgetMode::kWallClock;
  /// Iteration rate [1/s] that converts time_budget_s into an iteration
  /// budget in kIterations mode; ignored in kWallClock mode. It is the rate
  /// of the backend that solves: each backend's section of a run
  /// configuration holds its own measured rate (IpoptOptions,
  /// RiccatiIpmOptions, ... ::iterations_per_s; docs/solvers.md, "Iteration
  /// rates") and the planner solves with solve_options(config)
  /// (scenario/config.h), which sets this field from it. Not a configuration
  /// key of its own ("solver" has none): in RunConfig::solver it is unused.
  double iterations_per_s = 250.0;
  /// Iteration limit; running into it is kMaxIterations (a failure of the
  /// solve, not of the budget).
  int max_iterations = 200;
  /// Optimality tolerance (backend-specific meaning). Ipopt: its `tol` on the
  /// scaled NLP error; with the gradient-based objective scaling (~1e-2 on
  /// dtmpc's problems) 1e-4 is a dual infeasibility of ~1e-2 cost units.
  double tolerance = 1e-4;
  double constraint_tolerance = 1e-4;  ///< max constraint violation at success
  bool exact_hessian = true;           ///< false: limited-memory quasi-Newton
  int print_level = 0;                 ///< backend verbosity; 0 is silent

  /// kIterations mode: the iterations time_budget_s stands for,
  /// floor(time_budget_s * iterations_per_s) but at least 1 for a budget > 0
  /// (0 for a budget <= 0). kWallClock mode: 0 (no iteration budget).
  int iteration_budget() const;
  bool deterministic() const { return budget_mode == BudgetMode::kIterations; }

  /// Whether every field is usable; names the first offending field.
  bool IsValid(std::string* error) const;

  bool operator==(const SolverOptions&) const = default;
};

}  // namespace dtmpc
