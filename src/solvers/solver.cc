#include "dtmpc/solvers/solver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dtmpc/ocp/multiple_shooting.h"

#include <malloc.h>

namespace dtmpc {

bool tune_allocator_for_repeated_solves() {
  constexpr int kMiB = 1 << 20;
  bool ok = mallopt(M_MMAP_THRESHOLD, 64 * kMiB) == 1;
  ok = mallopt(M_TRIM_THRESHOLD, 256 * kMiB) == 1 && ok;
  ok = mallopt(M_TOP_PAD, 64 * kMiB) == 1 && ok;
  return ok;
}

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSuccess:
      return "success";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kTimeLimit:
      return "time_limit";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kNumericalError:
      return "numerical_error";
    case SolveStatus::kInvalidProblem:
      return "invalid_problem";
    case SolveStatus::kNotRun:
      return "not_run";
  }
  return "unknown";
}

std::string_view to_string(BudgetMode mode) {
  switch (mode) {
    case BudgetMode::kWallClock:
      return "wall_clock";
    case BudgetMode::kIterations:
      return "iterations";
  }
  return "unknown";
}

BudgetMode parse_budget_mode(std::string_view name) {
  if (name == "wall_clock") return BudgetMode::kWallClock;
  if (name == "iterations") return BudgetMode::kIterations;
  throw std::invalid_argument("unknown budget mode '" + std::string(name) +
                              "' (expected wall_clock or iterations)");
}

int SolverOptions::iteration_budget() const {
  if (budget_mode != BudgetMode::kIterations || !(time_budget_s > 0.0)) return 0;
  const double n = std::floor(time_budget_s * iterations_per_s);
  return static_cast<int>(std::clamp(n, 1.0, 1e9));
}

bool SolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (std::isnan(time_budget_s)) return fail("time_budget_s is NaN");
  if (!(iterations_per_s > 0.0) || !std::isfinite(iterations_per_s)) {
    return fail("iterations_per_s must be finite and > 0");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(tolerance > 0.0)) return fail("tolerance must be > 0");
  if (!(constraint_tolerance > 0.0)) return fail("constraint_tolerance must be > 0");
  return true;
}

std::unique_ptr<OcpTranscription> Solver::transcribe(const OcpProblem& problem) const {
  return std::make_unique<MultipleShootingNlp>(problem);
}

std::string SolveSummary::BriefReport() const {
  std::ostringstream out;
  out << solver << ": " << to_string(status) << " (" << raw_status_name << "), " << iterations
      << " iterations, " << wall_time_s * 1e3 << " ms (derivatives " << derivative_time_s * 1e3
      << " ms, functions " << function_time_s * 1e3 << " ms), objective " << objective;
  return out.str();
}

}  // namespace dtmpc
