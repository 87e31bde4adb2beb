// Ipopt backend: a TNLP adapter over dtmpc::Nlp, exact sparse Hessian by
// default, MUMPS (tuned and counted through the dmumps_c interposer), the
// budget (wall-clock seconds or an iteration count) enforced in the
// intermediate callback.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "dtmpc/solver_options/ipopt_options.h"
#include "dtmpc/solvers/library_versions.h"
#include "dtmpc/solvers/solver.h"

#include "mumps_interposer.h"
#include "solve_start.h"
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

namespace dtmpc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class TnlpAdapter final : public Ipopt::TNLP {
 public:
  TnlpAdapter(Nlp& nlp, const internal::Budget& budget, Clock::time_point start, double warm_mu,
              double warm_push)
      : nlp_(nlp), budget_(budget), start_(start), warm_mu_(warm_mu), warm_push_(warm_push) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac_g = nlp_.jacobian_pattern().nnz();
    nnz_h_lag = nlp_.hessian_pattern().nnz();
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    nlp_.get_bounds(x_l, x_u, g_l, g_u);
    for (int i = 0; i < n; ++i) {
      x_l[i] = std::max(x_l[i], -2e19);
      x_u[i] = std::min(x_u[i], 2e19);
    }
    for (int j = 0; j < m; ++j) {
      g_l[j] = std::max(g_l[j], -2e19);
      g_u[j] = std::min(g_u[j], 2e19);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_x) nlp_.get_initial_guess(x);
    if (init_z || init_lambda) {
      std::vector<double> lam(m), zl(n), zu(n);
      if (!nlp_.get_initial_multipliers(lam.data(), zl.data(), zu.data())) return false;
      if (init_lambda) std::copy(lam.begin(), lam.end(), lambda);
      if (init_z) {
        std::copy(zl.begin(), zl.end(), z_L);
        std::copy(zu.begin(), zu.end(), z_U);
        // A bound multiplier far below the central path (z (x - x_L) << mu),
        // e.g. 0 for a variable that had no counterpart in the previous
        // replan, makes the first Newton step for x of size mu / z and the
        // fraction-to-boundary rule then cuts every step to ~1e-8. Lift each
        // one to the central-path value mu / (x - x_L) of the warm point.
        // The distance is the one Ipopt starts from: a guess on (or past) a
        // bound is pushed warm_start_bound_push * max(1, |bound|) inside, so
        // a floor of 1e-8 would lift z to 1e5 there (z (x - x_L) = 100 mu,
        // a dual infeasibility of 1e5: s_dot = 0 of a stopping branch).
        if (warm_mu_ > 0.0) {
          std::vector<double> xl(n), xu(n), gl(m), gu(m), x0(n);
          nlp_.get_bounds(xl.data(), xu.data(), gl.data(), gu.data());
          nlp_.get_initial_guess(x0.data());
          for (int i = 0; i < n; ++i) {
            if (std::isfinite(xl[i]) && xl[i] > -1e19) {
              const double push = warm_push_ * std::max(1.0, std::abs(xl[i]));
              z_L[i] = std::max(z_L[i], warm_mu_ / std::max(x0[i] - xl[i], push));
            }
            if (std::isfinite(xu[i]) && xu[i] < 1e19) {
              const double push = warm_push_ * std::max(1.0, std::abs(xu[i]));
              z_U[i] = std::max(z_U[i], warm_mu_ / std::max(xu[i] - x0[i], push));
            }
          }
        }
      }
    }
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const auto t0 = Clock::now();
    const bool ok = nlp_.eval_f(x, &f);
    function_s += seconds_since(t0);
    return ok;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    const auto t0 = Clock::now();
    const bool ok = nlp_.eval_grad_f(x, g);
    derivative_s += seconds_since(t0);
    return ok;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    const auto t0 = Clock::now();
    const bool ok = nlp_.eval_g(x, g);
    function_s += seconds_since(t0);
    return ok;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* i_row, Ipopt::Index* j_col, Ipopt::Number* values) override {
    if (values == nullptr) {
      const SparsityPattern& p = nlp_.jacobian_pattern();
      std::copy_n(p.rows.begin(), nele, i_row);
      std::copy_n(p.cols.begin(), nele, j_col);
      return true;
    }
    const auto t0 = Clock::now();
    const bool ok = nlp_.eval_jacobian(x, values);
    derivative_s += seconds_since(t0);
    ++jacobians;
    return ok;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* i_row,
              Ipopt::Index* j_col, Ipopt::Number* values) override {
    if (values == nullptr) {
      const SparsityPattern& p = nlp_.hessian_pattern();
      std::copy_n(p.rows.begin(), nele, i_row);
      std::copy_n(p.cols.begin(), nele, j_col);
      return true;
    }
    const auto t0 = Clock::now();
    const bool ok = nlp_.eval_hessian(x, obj_factor, lambda, values);
    derivative_s += seconds_since(t0);
    ++hessians;
    return ok;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number,
                             Ipopt::Number inf_pr, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    last_inf_pr = inf_pr;
    // Called after iteration `iter` (0: the starting point), so stopping at
    // iter == the iteration budget has done exactly that many iterations.
    if ((budget_.iterations_are_budget && iter >= budget_.iterations) ||
        seconds_since(start_) > budget_.seconds) {
      out_of_time = true;
      return false;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    final_status = status;
    final_objective = obj;
    x_final.assign(x, x + n);
    std::vector<double> lam(lambda, lambda + m);
    nlp_.finalize(x, lam.data(), z_L, z_U);
    have_final = true;
  }

  double derivative_s = 0.0;
  double function_s = 0.0;
  int jacobians = 0;
  int hessians = 0;
  int iterations = 0;
  double last_inf_pr = 0.0;
  bool out_of_time = false;
  bool have_final = false;
  Ipopt::SolverReturn final_status = Ipopt::UNASSIGNED;
  double final_objective = 0.0;
  std::vector<double> x_final;

 private:
  Nlp& nlp_;
  internal::Budget budget_;
  Clock::time_point start_;
  double warm_mu_ = 0.0;    ///< barrier parameter of a warm start (0: no lifting)
  double warm_push_ = 0.0;  ///< Ipopt's warm_start_bound_push
};

const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown";
}

/// The one mapping from Ipopt's return codes to SolveStatus.
SolveStatus map_status(Ipopt::ApplicationReturnStatus s, bool out_of_time) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return SolveStatus::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::kAcceptable;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      return SolveStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::kTimeLimit;
    case Ipopt::User_Requested_Stop:
      return out_of_time ? SolveStatus::kTimeLimit : SolveStatus::kNumericalError;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
    case Ipopt::Invalid_Number_Detected:
      return SolveStatus::kInvalidProblem;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Diverging_Iterates:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error:
      return SolveStatus::kNumericalError;
  }
  return SolveStatus::kNumericalError;
}

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(IpoptOptions options) : ipopt_(std::move(options)) {}
  std::string name() const override { return "ipopt"; }

  SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) override {
    const auto start = Clock::now();
    SolveSummary summary;
    if (!internal::start_solve("ipopt", nlp, options, x, &summary)) return summary;
    if (internal::budget_is_zero(options, &summary)) return summary;
    Ipopt::SmartPtr<TnlpAdapter> tnlp =
        new TnlpAdapter(nlp, internal::budget_of(options), start, ipopt_.warm_mu_init,
                        std::max(ipopt_.warm_bound_push, 1e-8));
    if (!can_run(&summary)) return summary;  // *x is the initial guess (start_solve)
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    configure(*app, options, nlp);
    internal::reset_mumps_counts();
    internal::set_mumps_tuning({ipopt_.mumps_node_amalgamation, ipopt_.mumps_trace});
    // An empty file name: never read a stray ./ipopt.opt (runs must not
    // depend on the working directory); IpoptOptions::options_file opts in.
    Ipopt::ApplicationReturnStatus status = app->Initialize(ipopt_.options_file);
    summary.options_file = ipopt_.options_file;
    if (status == Ipopt::Solve_Succeeded) {
      try {
        status = app->OptimizeTNLP(tnlp);
      } catch (const std::exception& e) {
        status = Ipopt::NonIpopt_Exception_Thrown;
        summary.message = e.what();
      }
    }
    summary.raw_status = static_cast<int>(status);
    summary.raw_status_name = ipopt_status_name(status);
    summary.status = map_status(status, tnlp->out_of_time);
    if (summary.message.empty() || summary.message == "solve was not called") {
      summary.message = std::string("Ipopt: ") + summary.raw_status_name;
    }
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
    summary.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : tnlp->iterations;
    if (Ipopt::IsValid(stats)) {
      Ipopt::Number dual_inf, constr_viol, complementarity, kkt;
      Ipopt::Number s_dual_inf, s_constr_viol, s_compl, s_kkt;
      stats->Infeasibilities(dual_inf, constr_viol, complementarity, kkt);
      stats->ScaledInfeasibilities(s_dual_inf, s_constr_viol, s_compl, s_kkt);
      summary.max_constraint_violation = constr_viol;
    } else {
      summary.max_constraint_violation = tnlp->last_inf_pr;
    }
    summary.objective = tnlp->final_objective;
    summary.derivative_time_s = tnlp->derivative_s;
    summary.function_time_s = tnlp->function_s;
    summary.hessian_evaluations = tnlp->hessians;
    summary.jacobian_evaluations = tnlp->jacobians;
    if (internal::mumps_interposed()) {
      const internal::MumpsCounts mumps = internal::mumps_counts();
      summary.kkt_factorizations = mumps.factorizations;
      summary.kkt_solves = mumps.solves;
      summary.linear_solver_time_s = mumps.seconds;
      summary.mumps_node_amalgamation = mumps.node_amalgamation;
      summary.mumps_amalgamation_rejections = mumps.amalgamation_rejections;
    }
    if (tnlp->have_final) {
      *x = tnlp->x_final;
    } else {
      nlp_initial_guess(nlp, x);
    }
    summary.wall_time_s = seconds_since(start);
    return summary;
  }

 private:
  /// Whether Ipopt may run: MUMPS' entry point behind the interposer was
  /// found and the options file (if any) can be read. Otherwise fills the
  /// summary with the reason (never aborts, never silently skips the file).
  bool can_run(SolveSummary* summary) const {
    const std::string mumps = internal::mumps_entry_point_error();
    if (!mumps.empty()) {
      summary->status = SolveStatus::kNumericalError;
      summary->raw_status_name = "linear_solver_unavailable";
      summary->message = "Ipopt: " + mumps;
      return false;
    }
    if (!ipopt_.options_file.empty() && !std::ifstream(ipopt_.options_file).good()) {
      summary->status = SolveStatus::kInvalidProblem;
      summary->raw_status_name = "options_file_unreadable";
      summary->message = "Ipopt: cannot read the options file '" + ipopt_.options_file +
                         "' (ipopt.options_file; relative to the working directory)";
      return false;
    }
    return true;
  }

  static void nlp_initial_guess(Nlp& nlp, std::vector<double>* x) {
    x->assign(nlp.num_variables(), 0.0);
    nlp.get_initial_guess(x->data());
  }

  void configure(Ipopt::IpoptApplication& app, const SolverOptions& o, Nlp& nlp) const {
    Ipopt::OptionsList& opt = *app.Options();
    opt.SetIntegerValue("print_level", o.print_level);
    opt.SetStringValue("sb", "yes");
    opt.SetIntegerValue("max_iter", o.max_iterations);
    opt.SetNumericValue("tol", o.tolerance);
    opt.SetNumericValue("constr_viol_tol", o.constraint_tolerance);
    // A backstop behind the callback's wall-clock check; in kIterations mode
    // no clock may end a solve (Ipopt's default of 1e6 s stays).
    if (!o.deterministic()) {
      opt.SetNumericValue("max_cpu_time", std::max(o.time_budget_s * 4.0, 1e-3));
    }
    opt.SetStringValue("hessian_approximation", o.exact_hessian ? "exact" : "limited-memory");
    opt.SetStringValue("linear_solver", "mumps");
    opt.SetStringValue("mu_strategy", ipopt_.mu_strategy);
    opt.SetNumericValue("acceptable_tol", ipopt_.acceptable_tolerance);
    opt.SetIntegerValue("acceptable_iter", ipopt_.acceptable_iterations);
    opt.SetNumericValue("acceptable_constr_viol_tol", ipopt_.acceptable_constraint_tolerance);
    opt.SetNumericValue("compl_inf_tol", ipopt_.complementarity_tolerance);
    opt.SetStringValue("nlp_scaling_method", ipopt_.nlp_scaling_method);
    opt.SetIntegerValue("mumps_mem_percent", ipopt_.mumps_mem_percent);
    opt.SetIntegerValue("max_soc", ipopt_.max_soc);
    opt.SetIntegerValue("min_refinement_steps", ipopt_.min_refinement_steps);
    opt.SetIntegerValue("mumps_scaling", ipopt_.mumps_scaling);
    opt.SetIntegerValue("mumps_pivot_order", ipopt_.mumps_pivot_order);
    std::vector<double> lam(nlp.num_constraints()), zl(nlp.num_variables()),
        zu(nlp.num_variables());
    const bool warm =
        ipopt_.warm_start && nlp.get_initial_multipliers(lam.data(), zl.data(), zu.data());
    if (warm) {
      opt.SetStringValue("warm_start_init_point", "yes");
      opt.SetNumericValue("mu_init", ipopt_.warm_mu_init);
      opt.SetNumericValue("warm_start_bound_push", ipopt_.warm_bound_push);
      opt.SetNumericValue("warm_start_mult_bound_push", ipopt_.warm_bound_push);
      opt.SetNumericValue("warm_start_bound_frac", ipopt_.warm_bound_push);
      opt.SetNumericValue("warm_start_slack_bound_frac", ipopt_.warm_bound_push);
      opt.SetNumericValue("warm_start_slack_bound_push", ipopt_.warm_bound_push);
    } else {
      opt.SetStringValue("warm_start_init_point", "no");
      opt.SetNumericValue("mu_init", ipopt_.cold_mu_init);
      opt.SetNumericValue("constr_mult_init_max", ipopt_.constr_mult_init_max);
    }
    for (const auto& [k, v] : ipopt_.string_options) opt.SetStringValue(k, v);
    for (const auto& [k, v] : ipopt_.numeric_options) opt.SetNumericValue(k, v);
    for (const auto& [k, v] : ipopt_.integer_options) opt.SetIntegerValue(k, v);
  }

  IpoptOptions ipopt_;
};

}  // namespace

std::unique_ptr<Solver> make_ipopt_solver(IpoptOptions options) {
  return std::make_unique<IpoptSolver>(std::move(options));
}
std::unique_ptr<Solver> make_ipopt_solver() { return make_ipopt_solver(IpoptOptions{}); }

std::string ipopt_library_version() {
  return std::string(DTMPC_IPOPT_VERSION) + " (linear solver MUMPS)";
}

}  // namespace dtmpc
