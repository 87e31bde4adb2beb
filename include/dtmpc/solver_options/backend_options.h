#pragma once
// Settings specific to the NLopt SLSQP, Ceres and riccati_ipm backends
// (config keys "slsqp", "ceres" and "riccati_ipm"; plain data, the backends are made by
// solvers/backend_registry.h).
// The common settings are SolverOptions (solver_options.h), Ipopt's are in
// ipopt_options.h.
// docs/solvers.md explains the formulations and the measured comparison.

#include <string>
#include <vector>

#include "dtmpc/solver_options/ipopt_options.h"

namespace dtmpc {

/// The solver backends by name, in a fixed order (the first, "ipopt", is the
/// default of loop.solver): the values loop.solver accepts, each with its
/// section of BackendOptions. The registry (solvers/backend_registry.h)
/// registers exactly these, in this order, and says which can run here.
inline std::vector<std::string> solver_backend_names() {
  return {"ipopt", "slsqp", "ceres", "riccati_ipm"};
}

struct SlsqpOptions {
  /// Objective evaluations per second of replan time [1/s] in the iterations
  /// budget mode (NLopt counts evaluations). Not measured: Ipopt's reference
  /// rate (IpoptOptions::iterations_per_s); SLSQP misses the real-time budget
  /// in wall-clock mode anyway (docs/solvers.md, "Iteration rates").
  double iterations_per_s = 250.0;
  /// Relative objective and step tolerances (NLopt ftol_rel, xtol_rel),
  /// checked between line searches at feasible points. SolverOptions::tolerance
  /// is not used: a relative-decrease test at 1e-5 stops SLSQP far from the
  /// optimum on the OCP (its quasi-Newton steps are short there).
  double ftol_rel = 1e-10;
  double xtol_rel = 1e-10;
  /// Scale of the slack variables of the single-shooting NLP
  /// (SingleShootingNlp): variable = slack_scale * slack.
  double slack_scale = 100.0;
  /// NLopt counts evaluations, not SQP iterations: the evaluation limit is
  /// evaluations_per_iteration * SolverOptions::max_iterations.
  int evaluations_per_iteration = 3;

  bool operator==(const SlsqpOptions&) const = default;
};

struct CeresOptions {
  /// Levenberg-Marquardt iterations per second of replan time [1/s] in the
  /// iterations budget mode. Not measured: Ipopt's reference rate
  /// (IpoptOptions::iterations_per_s); Ceres misses the real-time budget in
  /// wall-clock mode anyway (docs/solvers.md, "Iteration rates").
  double iterations_per_s = 250.0;
  /// Cost residuals of the OCP transcription (ocp/least_squares_ocp.h): true
  /// gives every value-type residual the block Hessian's curvature
  /// (CostResiduals::kCurvature); false keeps the plain rank-one derivative
  /// of sqrt(2 w J) (CostResiduals::kValue).
  bool curvature_residuals = true;
  /// Augmented Lagrangian (PHR) outer loop: penalty rho_0, its growth when
  /// the violation does not shrink by `violation_decrease`, and its ceiling;
  /// a run still violating at the ceiling is reported as kInfeasible.
  double initial_penalty = 1000.0;
  double penalty_growth = 10.0;
  double max_penalty = 1e9;
  double violation_decrease = 0.25;
  int max_outer_iterations = 15;
  /// Variable bounds as augmented-Lagrangian rows (true) or as Ceres'
  /// parameter bounds (false: projected steps, which stall Levenberg-Marquardt
  /// when the unconstrained step leaves an active bound, e.g. HS071's x1 = 1).
  /// The final point is projected onto the bounds either way.
  bool bounds_as_constraints = true;
  /// "auto" (dense QR up to 50 variables, sparse normal Cholesky above),
  /// "dense_qr" or "sparse_normal_cholesky".
  std::string linear_solver = "auto";
  /// Inner (Levenberg-Marquardt) tolerances.
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;

  bool operator==(const CeresOptions&) const = default;
};

/// The riccati_ipm backend (solvers/riccati_ipm/interior_point.h): Ipopt's
/// algorithm with a Riccati recursion over the maneuver tree. Defaults equal
/// the Ipopt backend's (ipopt_options.h), so both stop at the same
/// tolerances; the settings they share have Ipopt's names.
struct RiccatiIpmOptions {
  /// Iterations per second of replan time [1/s] in the iterations budget
  /// mode: Ipopt's reference rate (IpoptOptions::iterations_per_s) times
  /// riccati_ipm's measured speed per iteration against Ipopt, side by side in
  /// one `dtmpc bench --only backends` run (the kinematic N = 60 two-branch
  /// replans of s_shape_two_groups and corner_180_two_groups:
  /// docs/data/iteration_rates.json from `dtmpc bench --rates`;
  /// docs/solvers.md, "Iteration rates").
  double iterations_per_s = 1730.0;
  double cold_mu_init = 1e-1;  ///< initial barrier parameter without multipliers
  double warm_mu_init = 1e-3;  ///< with the previous replan's multipliers
  /// Warm starts (primal and dual) when the NLP provides multipliers.
  bool warm_start = true;
  double warm_bound_push = 1e-6;  ///< push of a warm start into its bounds (Ipopt's warm_start_*)
  double acceptable_tolerance = 1e-3;
  int acceptable_iterations = 5;
  double acceptable_constraint_tolerance = 1e-3;
  /// Ipopt's compl_inf_tol (IpoptOptions::complementarity_tolerance) [cost units].
  double complementarity_tolerance = 1e-2;
  std::string nlp_scaling_method = "gradient-based";  ///< or "none"
  int max_soc = 4;                                    ///< second-order corrections per line search
  int max_refinement_steps = 10;                      ///< iterative refinement per solve

  bool operator==(const RiccatiIpmOptions&) const = default;
};

/// The settings of every backend, one section each (config keys "ipopt",
/// "slsqp", "ceres", "riccati_ipm"); make_solver() (solvers/backend_registry.h)
/// hands each backend its own.
struct BackendOptions {
  IpoptOptions ipopt;
  SlsqpOptions slsqp;
  CeresOptions ceres;
  RiccatiIpmOptions riccati_ipm;

  bool operator==(const BackendOptions&) const = default;
};

}  // namespace dtmpc
