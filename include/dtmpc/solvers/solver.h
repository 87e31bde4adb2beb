#pragma once
// The solver interface every backend implements: Options / Summary in the
// style of Ceres, one SolveStatus enum with the raw backend code kept, and a
// time budget on every solve (the planner is real-time code).
//
// A solver failure is a status, never an exception: backends catch their
// library's exceptions and report them in SolveSummary::message.
//
// Backends are interchangeable for the planner: it asks the solver for its
// transcription of the OcpProblem (Solver::transcribe), solves that Nlp and
// reads the plan back through OcpTranscription::solution_plan(). A backend
// that cannot express an Nlp (e.g. Ceres without a least-squares form)
// reports kInvalidProblem with a message saying why.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/ocp/transcription.h"
#include "dtmpc/solver_options/backend_options.h"
#include "dtmpc/solver_options/ipopt_options.h"
#include "dtmpc/solver_options/solver_options.h"

namespace dtmpc {

enum class SolveStatus {
  kSuccess,         ///< converged to the requested tolerances
  kAcceptable,      ///< converged to the acceptable (looser) tolerances
  kMaxIterations,   ///< iteration limit reached; the point may be usable
  kTimeLimit,       ///< the time budget ran out
  kInfeasible,      ///< the backend detected (local) infeasibility
  kNumericalError,  ///< evaluation or linear-algebra failure
  kInvalidProblem,  ///< bad problem data (sizes, NaN in the input, ...)
  kNotRun,          ///< solve() was not called
};
std::string_view to_string(SolveStatus status);

/// Whether the status carries a solution the planner may execute.
inline bool is_usable(SolveStatus status) {
  return status == SolveStatus::kSuccess || status == SolveStatus::kAcceptable;
}

struct SolveSummary {
  SolveStatus status = SolveStatus::kNotRun;
  std::string message = "solve was not called";
  std::string solver;  ///< backend name
  int raw_status = 0;  ///< the backend's own code
  std::string raw_status_name;
  int iterations = 0;
  double objective = 0.0;
  double wall_time_s = 0.0;        ///< the whole solve
  double derivative_time_s = 0.0;  ///< gradient, Jacobian and Hessian callbacks
  double function_time_s = 0.0;    ///< objective and constraint callbacks
  /// Wall time outside all callbacks, i.e. inside the backend itself.
  double backend_time_s() const { return wall_time_s - derivative_time_s - function_time_s; }
  int num_variables = 0;
  int num_constraints = 0;
  int hessian_evaluations = 0;
  int jacobian_evaluations = 0;
  /// Linear-system (KKT) factorizations, when the backend exposes them
  /// (Ipopt: counted through the MUMPS entry point); -1 when unknown.
  int kkt_factorizations = -1;
  int kkt_solves = -1;  ///< linear-system back-solves (same source as kkt_factorizations)
  /// Wall time inside the linear solver (MUMPS; riccati_ipm: its Riccati
  /// factorizations and solves), part of backend_time_s(); -1 unknown.
  double linear_solver_time_s = -1.0;
  /// Wall time of the backend's own setup inside solve() before its first
  /// iteration (riccati_ipm: the tree and its memory), part of
  /// backend_time_s(); -1 unknown.
  double setup_time_s = -1.0;
  /// riccati_ipm: the line search failed where Ipopt would have entered its
  /// feasibility restoration phase, which riccati_ipm does not have (the
  /// solve then fails with numerical_error).
  bool restoration_needed = false;
  double max_constraint_violation = 0.0;  ///< as the backend reports it
  /// MUMPS' node amalgamation KEEP(1) of the last analysis (Ipopt with the
  /// dmumps_c interposer, IpoptOptions::mumps_node_amalgamation); -1 when
  /// unknown or not MUMPS.
  int mumps_node_amalgamation = -1;
  /// Analyses the interposer's flops guard redid with MUMPS' default
  /// amalgamation (same source as mumps_node_amalgamation).
  int mumps_amalgamation_rejections = 0;
  std::string options_file;  ///< backend options file that was read ("" none)

  bool usable() const { return is_usable(status); }
  /// Whether a backend was run (not_run: a fault skipped it); only such solves have times and
  /// iterations, so solve-time statistics count these alone.
  bool ran() const { return status != SolveStatus::kNotRun; }
  std::string BriefReport() const;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  /// Solves `nlp` from its initial guess; writes the final point to *x
  /// (also when the status is not usable). Never throws for solver failures.
  virtual SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) = 0;
  /// This backend's transcription of `problem` (which must outlive it). The
  /// default is the sparse multiple-shooting NLP (ocp/multiple_shooting.h).
  virtual std::unique_ptr<OcpTranscription> transcribe(const OcpProblem& problem) const;
};

/// The Ipopt backend (exact sparse Hessian, MUMPS; solver_options/ipopt_options.h).
std::unique_ptr<Solver> make_ipopt_solver(IpoptOptions options);
std::unique_ptr<Solver> make_ipopt_solver();
/// NLopt LD_SLSQP on the condensed single-shooting NLP (dense; solver_options/backend_options.h).
std::unique_ptr<Solver> make_slsqp_solver(SlsqpOptions options);
std::unique_ptr<Solver> make_slsqp_solver();
/// Ceres on the least-squares form with an augmented-Lagrangian outer loop
/// (solver_options/backend_options.h).
std::unique_ptr<Solver> make_ceres_solver(CeresOptions options);
std::unique_ptr<Solver> make_ceres_solver();
/// Interior point with a Riccati recursion over the maneuver tree on the
/// sparse multiple-shooting NLP (solvers/riccati_ipm/; any other Nlp as a
/// one-node tree).
std::unique_ptr<Solver> make_riccati_ipm_solver(RiccatiIpmOptions options);
std::unique_ptr<Solver> make_riccati_ipm_solver();

}  // namespace dtmpc
