// The riccati_ipm backend: Solver::solve() over the interior-point loop of
// solvers/riccati_ipm/interior_point.h. A MultipleShootingNlp (the
// transcription every OCP gets, Solver::transcribe) is solved on its tree
// (OcpTreeView, fixed-size blocks for nx = 5 and 7); any other Nlp as a
// one-node tree (NlpTreeView). The budget is enforced at the start of every
// iteration (wall clock, or the iteration count in kIterations mode).

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/solvers/riccati_ipm/interior_point.h"
#include "dtmpc/solvers/riccati_ipm/nlp_tree_view.h"
#include "dtmpc/solvers/riccati_ipm/ocp_tree_view.h"
#include "dtmpc/solvers/solver.h"

#include "solve_start.h"  // src/solvers/ (dtmpc_solvers' private include directory)

namespace dtmpc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The one mapping from the loop's status to SolveStatus.
SolveStatus map_status(riccati::IpmStatus s) {
  switch (s) {
    case riccati::IpmStatus::kSuccess:
      return SolveStatus::kSuccess;
    case riccati::IpmStatus::kAcceptable:
      return SolveStatus::kAcceptable;
    case riccati::IpmStatus::kIterationLimit:
      return SolveStatus::kMaxIterations;
    case riccati::IpmStatus::kBudget:
      return SolveStatus::kTimeLimit;
    case riccati::IpmStatus::kEvaluationError:
      return SolveStatus::kInvalidProblem;
    case riccati::IpmStatus::kRestorationNeeded:
    case riccati::IpmStatus::kLinearSolverFailed:
    case riccati::IpmStatus::kTinyStep:
    case riccati::IpmStatus::kDiverging:
      return SolveStatus::kNumericalError;
  }
  return SolveStatus::kNumericalError;
}

class RiccatiIpmSolver final : public Solver {
 public:
  explicit RiccatiIpmSolver(RiccatiIpmOptions options) : ipm_(std::move(options)) {}
  std::string name() const override { return "riccati_ipm"; }

  SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) override {
    const auto start = Clock::now();
    SolveSummary summary;
    if (!internal::start_solve("riccati_ipm", nlp, options, x, &summary)) return summary;
    if (internal::budget_is_zero(options, &summary)) return summary;
    riccati::IpmOptions o = loop_options(options, nlp, start);
    try {
      if (auto* ms = dynamic_cast<MultipleShootingNlp*>(&nlp)) {
        const int nx = ms->problem().nx, nu = ms->problem().nu;
        if (nu == 3 && nx == 5) {
          run_ocp<3, 5>(*ms, o, start, &summary, x, &ws35_);
        } else if (nu == 3 && nx == 7) {
          run_ocp<3, 7>(*ms, o, start, &summary, x, &ws37_);
        } else {
          run_ocp<Eigen::Dynamic, Eigen::Dynamic>(*ms, o, start, &summary, x, &ws_dynamic_);
        }
      } else {
        run_nlp(nlp, o, start, &summary, x);
      }
    } catch (const std::invalid_argument& e) {
      drop_workspaces();
      summary.status = SolveStatus::kInvalidProblem;
      summary.raw_status = -1;
      summary.raw_status_name = "not_tree_structured";
      summary.message = std::string("riccati_ipm: not_tree_structured: ") + e.what();
    } catch (const std::exception& e) {
      drop_workspaces();
      summary.status = SolveStatus::kNumericalError;
      summary.raw_status = -2;
      summary.raw_status_name = "exception";
      summary.message = std::string("riccati_ipm: exception: ") + e.what();
    }
    summary.wall_time_s = seconds_since(start);
    return summary;
  }

 private:
  void drop_workspaces() {
    ws35_ = {};
    ws37_ = {};
    ws_dynamic_ = {};
  }

  riccati::IpmOptions loop_options(const SolverOptions& so, Nlp& nlp,
                                   Clock::time_point start) const {
    riccati::IpmOptions o;
    const internal::Budget budget = internal::budget_of(so);
    o.max_iterations = budget.iterations;
    o.iterations_are_budget = budget.iterations_are_budget;
    o.time_limit_s = budget.seconds;
    o.start = start;
    o.tol = so.tolerance;
    o.constr_viol_tol = so.constraint_tolerance;
    o.compl_inf_tol = ipm_.complementarity_tolerance;
    o.acceptable_tol = ipm_.acceptable_tolerance;
    o.acceptable_iter = ipm_.acceptable_iterations;
    o.acceptable_constr_viol_tol = ipm_.acceptable_constraint_tolerance;
    o.gradient_scaling = ipm_.nlp_scaling_method == "gradient-based";
    o.max_soc = ipm_.max_soc;
    o.max_refinement_steps = ipm_.max_refinement_steps;
    o.print_level = so.print_level;
    // Warm: the multipliers the NLP offers, a small barrier parameter and
    // pushes (Ipopt's warm_start_* options as the Ipopt backend sets them).
    std::vector<double> lam(nlp.num_constraints()), zl(nlp.num_variables()),
        zu(nlp.num_variables());
    o.warm_start = ipm_.warm_start && nlp.get_initial_multipliers(lam.data(), zl.data(), zu.data());
    if (o.warm_start) {
      o.mu_init = ipm_.warm_mu_init;
      o.bound_push = o.bound_frac = ipm_.warm_bound_push;
      o.warm_mult_bound_push = ipm_.warm_bound_push;
    } else {
      o.mu_init = ipm_.cold_mu_init;
    }
    return o;
  }

  static void fill_summary(const riccati::IpmResult& r, double setup_s, SolveSummary* s) {
    s->status = map_status(r.status);
    s->raw_status = static_cast<int>(r.status);
    s->raw_status_name = riccati::to_string(r.status);
    s->message = std::string("riccati_ipm: ") + s->raw_status_name;
    s->iterations = r.iterations;
    s->objective = r.objective;
    s->derivative_time_s = r.derivative_time_s;
    s->function_time_s = r.function_time_s;
    s->linear_solver_time_s = r.linear_solver_time_s;
    s->setup_time_s = setup_s;
    s->kkt_factorizations = r.factorizations;
    s->kkt_solves = r.solves;
    s->hessian_evaluations = r.derivative_evaluations;
    s->jacobian_evaluations = r.derivative_evaluations;
    s->max_constraint_violation = r.constraint_violation;
    s->restoration_needed = r.restoration_needed;
  }

  /// The view and the loop of the last replan, kept for the next one: a
  /// replan of the same structure (the usual case) rebinds them instead of
  /// building and sizing everything again (OcpTreeView::rebind).
  template <int NU, int NX>
  struct Workspace {
    std::unique_ptr<riccati::OcpTreeView<NU, NX>> view;
    std::unique_ptr<riccati::InteriorPoint<NU, NX>> ipm;
  };

  template <int NU, int NX>
  void run_ocp(MultipleShootingNlp& nlp, const riccati::IpmOptions& o, Clock::time_point start,
               SolveSummary* summary, std::vector<double>* x, Workspace<NU, NX>* ws) const {
    if (ws->view && ws->view->rebind(nlp)) {
      ws->ipm->set_options(o);
    } else {
      ws->ipm.reset();
      ws->view = std::make_unique<riccati::OcpTreeView<NU, NX>>(nlp);
      ws->ipm = std::make_unique<riccati::InteriorPoint<NU, NX>>(*ws->view, o);
    }
    const double setup_s = seconds_since(start);
    const riccati::IpmResult r = ws->ipm->run();
    const riccati::InteriorPoint<NU, NX>& ipm = *ws->ipm;
    ws->view->finalize(ipm.x().data(), ipm.y_dyn().data(), ipm.y_rows().data(), ipm.z_l().data(),
                       ipm.z_u().data(), x);
    fill_summary(r, setup_s, summary);
    summary->message += " (" + ws->view->tree().describe() + ")";
  }

  void run_nlp(Nlp& nlp, const riccati::IpmOptions& o, Clock::time_point start,
               SolveSummary* summary, std::vector<double>* x) const {
    riccati::NlpTreeView view(nlp);
    riccati::InteriorPoint<Eigen::Dynamic, Eigen::Dynamic> ipm(view, o);
    const double setup_s = seconds_since(start);
    const riccati::IpmResult r = ipm.run();
    view.finalize(ipm.x().data(), ipm.y_rows().data(), ipm.z_l().data(), ipm.z_u().data());
    *x = ipm.x();
    fill_summary(r, setup_s, summary);
  }

  RiccatiIpmOptions ipm_;
  Workspace<3, 5> ws35_;
  Workspace<3, 7> ws37_;
  Workspace<Eigen::Dynamic, Eigen::Dynamic> ws_dynamic_;
};

}  // namespace

std::unique_ptr<Solver> make_riccati_ipm_solver(RiccatiIpmOptions options) {
  return std::make_unique<RiccatiIpmSolver>(std::move(options));
}
std::unique_ptr<Solver> make_riccati_ipm_solver() {
  return make_riccati_ipm_solver(RiccatiIpmOptions{});
}

}  // namespace dtmpc
