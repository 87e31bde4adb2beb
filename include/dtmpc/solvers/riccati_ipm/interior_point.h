#pragma once
// The interior-point loop of the riccati_ipm backend: Ipopt's primal-dual
// barrier method (Waechter & Biegler, "On the implementation of an
// interior-point filter line-search algorithm for large-scale nonlinear
// programming", Math. Program. 106, 2006; section numbers below are theirs)
// on a TreeProblem (tree_problem.h), with every Newton system solved by the
// tree Riccati recursion (tree_riccati.h).
//
// Followed from Ipopt, with its default constants (IpmOptions):
//  - the NLP as Ipopt sees it: bounds relaxed by bound_relax_factor, general
//    inequality rows g - s = 0 with slacks s in [g_l, g_u], gradient-based
//    scaling of the objective and of every row (max gradient 100, at the
//    starting point), the linear damping kappa_d of single bounds (3.7);
//  - the monotone (Fiacco-McCormick) barrier update with the fast decrease
//    (3.2; mu floor min(tol, s_f compl_inf_tol) / (kappa_eps + 1)), the
//    fraction-to-the-boundary rule tau = max(tau_min, 1 - mu), primal-dual
//    bound multipliers with the kappa_sigma safeguard (3.4);
//  - the filter line search with the switching condition, Armijo, second-order
//    corrections (up to max_soc) and the soft restoration step (3.3, 3.6);
//  - inertia correction (3.1): the Riccati pivots' Cholesky factorizations
//    are the inertia test; on failure delta_w follows Ipopt's schedule
//    (delta_w0 1e-4, x 1/3 from the last value, x 8 / x 100 upward), a
//    singular root equality Jacobian gets delta_c = 1e-8 mu^(1/4);
//  - iterative refinement of each solve on the unreduced system;
//  - the scaled and unscaled termination tests and the acceptable level,
//    tiny-step detection; honour_original_bounds on the final point.
// Not followed: the restoration phase (3.3). Where Ipopt would enter it the
// loop stops with kRestorationNeeded (IpmResult::restoration_needed), a
// failure the caller reports as a status. No watchdog, no adaptive mu.
//
// Warm starts take the problem's multipliers (initial_multipliers), push them
// to at least warm_mult_bound_push and lift every bound and slack multiplier
// to at least the central-path value mu_init / distance of the starting point
// (the Ipopt adapter does the same for Ipopt's bound multipliers); before
// that, an exact-penalty slack at its bound is moved onto the central path
// (distance mu / z_a, multiplier z_a its stationarity value).
//
// Evaluations: the line search's first trial point is evaluated with its
// derivatives in one pass, into a second set of KKT blocks, and an accepted
// full step needs no evaluation of its own (unless the previous line search
// rejected its first trial: then values alone, as Ipopt).
//
// Memory: everything is sized in the constructor from the problem's tree;
// run() does not allocate (for the fixed-size instantiations).

#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dtmpc/solvers/riccati_ipm/tree_problem.h"
#include "dtmpc/solvers/riccati_ipm/tree_riccati.h"

namespace dtmpc::riccati {

/// Ipopt's constants (names as Ipopt's options) and the budget of one run.
struct IpmOptions {
  // Termination (Ipopt: tol, dual_inf_tol, constr_viol_tol, compl_inf_tol, acceptable_*).
  double tol = 1e-4;
  double dual_inf_tol = 1.0;
  double constr_viol_tol = 1e-4;
  double compl_inf_tol = 1e-2;
  double acceptable_tol = 1e-3;
  int acceptable_iter = 5;
  double acceptable_dual_inf_tol = 1e10;
  double acceptable_constr_viol_tol = 1e-3;
  double acceptable_compl_inf_tol = 1e-2;
  double s_max = 100.0;
  // Budget: at most max_iterations iterations (reaching them is kIterationLimit,
  // or kBudget when iterations_are_budget), at most time_limit_s of wall clock
  // from `start` (kBudget).
  int max_iterations = 3000;
  bool iterations_are_budget = false;
  double time_limit_s = std::numeric_limits<double>::infinity();
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  // Barrier parameter (mu_init, barrier_tol_factor, mu_linear_decrease_factor,
  // mu_superlinear_decrease_power, tau_min).
  double mu_init = 0.1;
  double kappa_eps = 10.0;
  double kappa_mu = 0.2;
  double theta_mu = 1.5;
  double tau_min = 0.99;
  // Starting point (bound_push, bound_frac, slack_bound_push, slack_bound_frac,
  // bound_mult_init_val, warm_start_mult_bound_push, bound_relax_factor, kappa_d, kappa_sigma).
  bool warm_start = false;  ///< use the problem's multipliers
  double bound_push = 1e-2;
  double bound_frac = 1e-2;
  double bound_mult_init_val = 1.0;
  double warm_mult_bound_push = 1e-6;
  /// Largest move of a warm-started exact-penalty slack onto the central
  /// path (InteriorPoint: a slack at its bound starts mu / z_a from it).
  double warm_center_max_push = 1e-3;
  double bound_relax_factor = 1e-8;
  double kappa_d = 1e-5;
  double kappa_sigma = 1e10;
  // Scaling (nlp_scaling_method gradient-based, nlp_scaling_max_gradient, nlp_scaling_min_value).
  bool gradient_scaling = true;
  double scaling_max_gradient = 100.0;
  double scaling_min_value = 1e-8;
  // Filter line search (gamma_theta, gamma_phi, delta, s_theta, s_phi, eta_phi,
  // theta_max_fact, theta_min_fact, alpha_min_frac, alpha_red_factor, obj_max_inc,
  // max_soc, kappa_soc, soft_resto_pderror_reduction_factor, max_soft_resto_iters).
  double gamma_theta = 1e-5;
  double gamma_phi = 1e-8;
  double delta = 1.0;
  double s_theta = 1.1;
  double s_phi = 2.3;
  double eta_phi = 1e-8;
  double theta_max_fact = 1e4;
  double theta_min_fact = 1e-4;
  double alpha_min_frac = 0.05;
  double alpha_red_factor = 0.5;
  double obj_max_inc = 5.0;
  int max_soc = 4;
  double kappa_soc = 0.99;
  double soft_resto_factor = 0.9999;
  int max_soft_resto_iters = 10;
  double tiny_step_tol = 10.0 * std::numeric_limits<double>::epsilon();
  double tiny_step_y_tol = 1e-2;
  // Inertia correction (first_hessian_perturbation, min_hessian_perturbation,
  // max_hessian_perturbation, perturb_dec_fact, perturb_inc_fact,
  // perturb_inc_fact_first, jacobian_regularization_value, jacobian_regularization_exponent).
  double delta_w0 = 1e-4;
  double delta_w_min = 1e-20;
  double delta_w_max = 1e40;
  double kappa_w_minus = 1.0 / 3.0;
  double kappa_w_plus = 8.0;
  double kappa_w_plus_bar = 100.0;
  double delta_c_bar = 1e-8;
  double kappa_c = 0.25;
  // Iterative refinement (min/max_refinement_steps, residual_ratio_max, residual_ratio_singular).
  int min_refinement_steps = 0;
  int max_refinement_steps = 10;
  double residual_ratio_max = 1e-10;
  double residual_ratio_singular = 1e-5;
  /// > 0: one line per iteration on stderr (Ipopt's columns: objective,
  /// inf_pr, inf_du, lg(mu), ||d||, lg(rg), alpha_du, alpha_pr, ls).
  int print_level = 0;
};

enum class IpmStatus {
  kSuccess,             ///< tol and the unscaled tolerances met
  kAcceptable,          ///< the acceptable level held for acceptable_iter iterations
  kIterationLimit,      ///< max_iterations reached (not the budget)
  kBudget,              ///< the iteration budget or the wall-clock limit ran out
  kRestorationNeeded,   ///< the line search failed where Ipopt restores feasibility
  kLinearSolverFailed,  ///< no regularisation gave the right inertia
  kEvaluationError,     ///< non-finite values at the starting point
  kTinyStep,            ///< search direction too small at the smallest mu
  kDiverging,           ///< |x| beyond 1e20
};
const char* to_string(IpmStatus s);

struct IpmResult {
  IpmStatus status = IpmStatus::kEvaluationError;
  int iterations = 0;
  int factorizations = 0;  ///< Riccati factorizations (every delta_w trial counts)
  int solves = 0;          ///< back-solves (refinement and SOC included)
  int soc_steps = 0;       ///< accepted second-order corrections
  int soft_restoration_steps = 0;
  int regularized_iterations = 0;  ///< iterations that needed delta_w > 0
  double objective = 0.0;          ///< unscaled f at the final point
  double mu = 0.0;
  double dual_infeasibility = 0.0;  ///< unscaled, at the final point
  double constraint_violation = 0.0;
  double complementarity = 0.0;
  double scaled_error = 0.0;
  double objective_scaling = 1.0;
  bool restoration_needed = false;
  double derivative_time_s = 0.0;     ///< eval_all
  double function_time_s = 0.0;       ///< eval_values (trial points)
  double linear_solver_time_s = 0.0;  ///< factorize + solve
  int function_evaluations = 0;
  int derivative_evaluations = 0;
};

template <int NU, int NX>
class InteriorPoint {
 public:
  /// Sizes every vector and the linear solver for `problem`'s tree (keeps a
  /// reference to problem, which must outlive this object).
  InteriorPoint(TreeProblem<NU, NX>& problem, const IpmOptions& options);
  ~InteriorPoint();
  InteriorPoint(const InteriorPoint&) = delete;
  InteriorPoint& operator=(const InteriorPoint&) = delete;

  /// Options (and budget) of the next run(); the memory stays.
  void set_options(const IpmOptions& options);
  /// Runs from the problem's starting point. Allocates nothing (fixed sizes).
  IpmResult run();

  /// The final point and its multipliers, unscaled, in the convention of
  /// TreeProblem::initial_multipliers (valid after run()).
  const std::vector<double>& x() const { return x_out_; }
  const std::vector<double>& y_dyn() const { return y_dyn_out_; }
  const std::vector<double>& y_rows() const { return y_rows_out_; }
  const std::vector<double>& z_l() const { return zl_out_; }
  const std::vector<double>& z_u() const { return zu_out_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<double> x_out_, y_dyn_out_, y_rows_out_, zl_out_, zu_out_;
};

extern template class InteriorPoint<3, 5>;
extern template class InteriorPoint<3, 7>;
extern template class InteriorPoint<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
