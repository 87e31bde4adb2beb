#include "dtmpc/solvers/solver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dtmpc/ocp/multiple_shooting.h"

namespace dtmpc {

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
