#pragma once
// The start every backend's Solver::solve() shares, so all three answer bad
// options and a zero budget the same way.

#include <limits>
#include <string>
#include <vector>

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/solvers/solver.h"

namespace dtmpc::internal {

/// Names the backend and the problem size in *summary and sets *x to the
/// NLP's initial guess (the Solver contract: *x is written on every exit).
/// Returns false, with *summary final (kInvalidProblem), when `options` are
/// invalid.
inline bool start_solve(std::string backend, Nlp& nlp, const SolverOptions& options,
                        std::vector<double>* x, SolveSummary* summary) {
  summary->solver = std::move(backend);
  summary->num_variables = nlp.num_variables();
  summary->num_constraints = nlp.num_constraints();
  x->assign(nlp.num_variables(), 0.0);
  nlp.get_initial_guess(x->data());
  std::string error;
  if (!options.IsValid(&error)) {
    summary->status = SolveStatus::kInvalidProblem;
    summary->message = "invalid solver options: " + error;
    return false;
  }
  return true;
}

/// What a backend enforces for SolverOptions' budget.
struct Budget {
  /// Wall-clock seconds (+inf in kIterations mode: no clock decides).
  double seconds = 0.0;
  /// Iterations allowed: max_iterations, or the iteration budget when it is
  /// smaller (kIterations mode).
  int iterations = 0;
  /// Whether `iterations` is the budget, so that reaching it is kTimeLimit
  /// (else it is max_iterations and reaching it is kMaxIterations).
  bool iterations_are_budget = false;
};

inline Budget budget_of(const SolverOptions& options) {
  Budget b;
  b.iterations = options.max_iterations;
  if (!options.deterministic()) {
    b.seconds = options.time_budget_s;
    return b;
  }
  b.seconds = std::numeric_limits<double>::infinity();
  const int budget = options.iteration_budget();
  if (budget < options.max_iterations) {
    b.iterations = budget;
    b.iterations_are_budget = true;
  }
  return b;
}

/// True, with *summary final (kTimeLimit), when the budget allows no iteration.
inline bool budget_is_zero(const SolverOptions& options, SolveSummary* summary) {
  if (options.time_budget_s > 0.0) return false;
  summary->status = SolveStatus::kTimeLimit;
  summary->message = "time budget is zero: no iteration was attempted";
  return true;
}

}  // namespace dtmpc::internal
