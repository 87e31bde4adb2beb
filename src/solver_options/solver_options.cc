#include "dtmpc/solver_options/solver_options.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dtmpc {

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

}  // namespace dtmpc
