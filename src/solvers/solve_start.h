#pragma once
// The start every backend's Solver::solve() shares, so all three answer bad
// options and a zero budget the same way.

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

/// True, with *summary final (kTimeLimit), when the budget allows no iteration.
inline bool budget_is_zero(const SolverOptions& options, SolveSummary* summary) {
  if (options.time_budget_s > 0.0) return false;
  summary->status = SolveStatus::kTimeLimit;
  summary->message = "time budget is zero: no iteration was attempted";
  return true;
}

}  // namespace dtmpc::internal
