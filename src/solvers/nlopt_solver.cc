// NLopt LD_SLSQP backend: a dense adapter over dtmpc::Nlp. Its OCP
// transcription is the condensed single-shooting NLP (ocp/single_shooting.h);
// any other Nlp is solved the same way, its sparse Jacobian scattered into
// a dense matrix.
//
// Rows l <= g <= u become NLopt vector constraints: l == u an equality
// g - u = 0, otherwise one inequality per finite side (g - u <= 0,
// l - g <= 0), all with tolerance SolverOptions::constraint_tolerance.
// Variable bounds stay bounds. The time budget is set_maxtime plus a check in
// every callback that calls force_stop; in kIterations mode the check counts
// evaluations (SlsqpOptions::evaluations_per_iteration per budget iteration)
// instead of reading the clock.
//
// "iterations" in the summary are objective evaluations (NLopt does not
// expose SLSQP's major iterations); every evaluation includes the gradient.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

#include <nlopt.hpp>

#include "dtmpc/ocp/single_shooting.h"
#include "dtmpc/solver_options/backend_options.h"
#include "dtmpc/solvers/library_versions.h"
#include "dtmpc/solvers/solver.h"

#include "solve_start.h"

namespace dtmpc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Context {
  Nlp* nlp = nullptr;
  nlopt::opt* opt = nullptr;
  int n = 0;
  int m = 0;
  std::vector<double> g_l, g_u;
  std::vector<int> eq_rows, upper_rows, lower_rows;
  Clock::time_point start;
  double budget_s = 0.0;
  /// Objective evaluations the iteration budget allows (kIterations mode), else 0.
  int budget_evaluations = 0;

  std::vector<double> x_g, x_jac;  // points of the cached g and Jacobian
  bool have_g = false, have_jac = false;
  bool g_ok = true, jac_ok = true;
  std::vector<double> g, jac_values, dense;  // dense: m x n row-major

  bool out_of_time = false;
  bool eval_failed = false;
  int evaluations = 0;
  int jacobians = 0;
  double function_s = 0.0, derivative_s = 0.0;

  bool in_time() {
    const bool within = budget_evaluations > 0 ? evaluations <= budget_evaluations
                                               : seconds_since(start) <= budget_s;
    if (within) return true;
    out_of_time = true;
    opt->force_stop();
    return false;
  }
  void fail() {
    eval_failed = true;
    opt->force_stop();
  }
  bool same(const std::vector<double>& cached, const double* x) const {
    return std::memcmp(cached.data(), x, sizeof(double) * n) == 0;
  }
  bool ensure_g(const double* x) {
    if (!have_g || !same(x_g, x)) {
      const auto t0 = Clock::now();
      x_g.assign(x, x + n);
      g_ok = nlp->eval_g(x, g.data());
      have_g = true;
      function_s += seconds_since(t0);
    }
    return g_ok;
  }
  bool ensure_jacobian(const double* x) {
    if (!have_jac || !same(x_jac, x)) {
      const auto t0 = Clock::now();
      x_jac.assign(x, x + n);
      jac_ok = nlp->eval_jacobian(x, jac_values.data());
      const SparsityPattern& p = nlp->jacobian_pattern();
      std::fill(dense.begin(), dense.end(), 0.0);
      for (int e = 0; e < p.nnz(); ++e) {
        dense[static_cast<size_t>(p.rows[e]) * n + p.cols[e]] += jac_values[e];
      }
      have_jac = true;
      ++jacobians;
      derivative_s += seconds_since(t0);
    }
    return jac_ok;
  }
};

double objective(unsigned, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  ++c.evaluations;
  if (!c.in_time()) return HUGE_VAL;
  double f = 0.0;
  auto t0 = Clock::now();
  bool ok = c.nlp->eval_f(x, &f);
  c.function_s += seconds_since(t0);
  if (ok && grad != nullptr) {
    t0 = Clock::now();
    ok = c.nlp->eval_grad_f(x, grad);
    c.derivative_s += seconds_since(t0);
  }
  if (!ok) {
    c.fail();
    return HUGE_VAL;
  }
  return f;
}

/// Fills `result` (and grad rows) for rows `rows` with sign +1 (g - bound) or -1 (bound - g).
bool fill_rows(Context& c, const double* x, double* result, double* grad, int offset,
               const std::vector<int>& rows, double sign, const std::vector<double>& bound) {
  for (size_t k = 0; k < rows.size(); ++k) {
    const int r = rows[k];
    result[offset + k] = sign * (c.g[r] - bound[r]);
    if (grad != nullptr) {
      const double* row = c.dense.data() + static_cast<size_t>(r) * c.n;
      double* out = grad + static_cast<size_t>(offset + k) * c.n;
      for (int j = 0; j < c.n; ++j) out[j] = sign * row[j];
    }
  }
  (void)x;
  return true;
}

bool prepare(Context& c, unsigned m, double* result, const double* x, double* grad) {
  if (!c.in_time()) {
    std::fill(result, result + m, HUGE_VAL);
    return false;
  }
  bool ok = c.ensure_g(x);
  if (ok && grad != nullptr) ok = c.ensure_jacobian(x);
  if (!ok) {
    c.fail();
    std::fill(result, result + m, HUGE_VAL);
  }
  return ok;
}

void inequalities(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  if (!prepare(c, m, result, x, grad)) return;
  fill_rows(c, x, result, grad, 0, c.upper_rows, 1.0, c.g_u);
  fill_rows(c, x, result, grad, static_cast<int>(c.upper_rows.size()), c.lower_rows, -1.0, c.g_l);
}

void equalities(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  if (!prepare(c, m, result, x, grad)) return;
  fill_rows(c, x, result, grad, 0, c.eq_rows, 1.0, c.g_u);
}

const char* result_name(nlopt::result r) {
  return nlopt_result_to_string(static_cast<nlopt_result>(r));
}

/// The one mapping from NLopt's results to SolveStatus. `feasible`: the
/// final point meets every row and bound within the constraint tolerance.
SolveStatus map_status(nlopt::result r, bool out_of_time, bool feasible) {
  switch (r) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      return feasible ? SolveStatus::kSuccess : SolveStatus::kInfeasible;
    case nlopt::ROUNDOFF_LIMITED:
      // Positive directional derivative in the line search (or a singular
      // LSQ subproblem) at a point that could not be improved in floating
      // point: usable only when feasible, never as a full success.
      return feasible ? SolveStatus::kAcceptable : SolveStatus::kNumericalError;
    case nlopt::MAXEVAL_REACHED:
      return SolveStatus::kMaxIterations;
    case nlopt::MAXTIME_REACHED:
      return SolveStatus::kTimeLimit;
    case nlopt::FORCED_STOP:
      return out_of_time ? SolveStatus::kTimeLimit : SolveStatus::kNumericalError;
    case nlopt::FAILURE:
      // SLSQP reports "inequality constraints incompatible" (its mode 4) as
      // a generic failure; at an infeasible point that is what it means.
      return feasible ? SolveStatus::kNumericalError : SolveStatus::kInfeasible;
    case nlopt::INVALID_ARGS:
      return SolveStatus::kInvalidProblem;
    case nlopt::OUT_OF_MEMORY:
    case nlopt::NUM_FAILURES:
    case nlopt::NUM_RESULTS:
      return SolveStatus::kNumericalError;
  }
  return SolveStatus::kNumericalError;
}

class SlsqpSolver final : public Solver {
 public:
  explicit SlsqpSolver(SlsqpOptions options) : slsqp_(options) {}
  std::string name() const override { return "slsqp"; }

  std::unique_ptr<OcpTranscription> transcribe(const OcpProblem& problem) const override {
    return std::make_unique<SingleShootingNlp>(problem, slsqp_.slack_scale);
  }

  SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) override {
    const auto start = Clock::now();
    SolveSummary summary;
    if (!internal::start_solve("slsqp", nlp, options, x, &summary)) return summary;
    if (internal::budget_is_zero(options, &summary)) return summary;
    const int n = nlp.num_variables();
    const int m = nlp.num_constraints();

    Context c;
    c.nlp = &nlp;
    c.n = n;
    c.m = m;
    c.start = start;
    const internal::Budget budget = internal::budget_of(options);
    c.budget_s = budget.seconds;
    if (budget.iterations_are_budget) {
      c.budget_evaluations = std::max(1, slsqp_.evaluations_per_iteration * budget.iterations);
    }
    std::vector<double> x_l(n), x_u(n);
    c.g_l.resize(m);
    c.g_u.resize(m);
    nlp.get_bounds(x_l.data(), x_u.data(), c.g_l.data(), c.g_u.data());
    for (int r = 0; r < m; ++r) {
      const bool lo = std::isfinite(c.g_l[r]);
      const bool hi = std::isfinite(c.g_u[r]);
      if (lo && hi && c.g_l[r] == c.g_u[r]) {
        c.eq_rows.push_back(r);
        continue;
      }
      if (hi) c.upper_rows.push_back(r);
      if (lo) c.lower_rows.push_back(r);
    }
    if (static_cast<int>(c.eq_rows.size()) > n) {
      summary.status = SolveStatus::kInvalidProblem;
      summary.message = "SLSQP needs at most as many equality rows as variables";
      return summary;
    }
    c.g.assign(m, 0.0);
    c.jac_values.assign(nlp.jacobian_pattern().nnz(), 0.0);
    c.dense.assign(static_cast<size_t>(m) * n, 0.0);
    for (int i = 0; i < n; ++i) (*x)[i] = std::clamp((*x)[i], x_l[i], x_u[i]);

    nlopt::result result = nlopt::FAILURE;
    std::string what;
    try {
      nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
      c.opt = &opt;
      opt.set_lower_bounds(x_l);
      opt.set_upper_bounds(x_u);
      opt.set_min_objective(objective, &c);
      const int num_ineq = static_cast<int>(c.upper_rows.size() + c.lower_rows.size());
      if (num_ineq > 0) {
        opt.add_inequality_mconstraint(inequalities, &c,
                                       std::vector<double>(num_ineq, options.constraint_tolerance));
      }
      if (!c.eq_rows.empty()) {
        opt.add_equality_mconstraint(
            equalities, &c, std::vector<double>(c.eq_rows.size(), options.constraint_tolerance));
      }
      opt.set_ftol_rel(slsqp_.ftol_rel);
      opt.set_xtol_rel(slsqp_.xtol_rel);
      opt.set_maxeval(std::max(1, slsqp_.evaluations_per_iteration * options.max_iterations));
      if (!options.deterministic()) {
        opt.set_maxtime(std::max(1e-6, options.time_budget_s - seconds_since(start)));
      }
      double f = 0.0;
      try {
        result = opt.optimize(*x, f);
      } catch (const nlopt::roundoff_limited&) {
        result = nlopt::ROUNDOFF_LIMITED;
      } catch (const nlopt::forced_stop&) {
        result = nlopt::FORCED_STOP;
      }
      summary.objective = f;
      if (const char* msg = opt.get_errmsg()) what = msg;
    } catch (const std::invalid_argument& e) {
      result = nlopt::INVALID_ARGS;
      what = e.what();
    } catch (const std::bad_alloc&) {
      result = nlopt::OUT_OF_MEMORY;
      what = "out of memory";
    } catch (const std::runtime_error& e) {
      result = nlopt::FAILURE;
      what = e.what();
    }
    c.opt = nullptr;

    // The backend's own feasibility check at the returned point (the planner
    // and `dtmpc compare` judge plans with evaluate_plan instead).
    double violation = 0.0;
    bool finite = true;
    {
      std::vector<double> g(m);
      finite = nlp.eval_g(x->data(), g.data());
      for (int r = 0; r < m; ++r) {
        violation = std::max({violation, g[r] - c.g_u[r], c.g_l[r] - g[r]});
      }
      for (int i = 0; i < n; ++i) {
        violation = std::max({violation, (*x)[i] - x_u[i], x_l[i] - (*x)[i]});
      }
      double f = 0.0;
      if (nlp.eval_f(x->data(), &f)) summary.objective = f;
    }
    const bool feasible = finite && violation <= options.constraint_tolerance;
    summary.max_constraint_violation = finite ? violation : kInfinity;
    summary.raw_status = static_cast<int>(result);
    summary.raw_status_name = result_name(result);
    summary.status = map_status(result, c.out_of_time, feasible);
    if (c.eval_failed && summary.status == SolveStatus::kNumericalError) {
      what = "a callback returned a non-finite value";
    }
    summary.message = "NLopt SLSQP: " + summary.raw_status_name;
    if (!what.empty()) summary.message += " (" + what + ")";
    if (!feasible)
      summary.message += "; final point violates its rows by " + std::to_string(violation);
    summary.iterations = c.evaluations;
    summary.jacobian_evaluations = c.jacobians;
    summary.function_time_s = c.function_s;
    summary.derivative_time_s = c.derivative_s;
    nlp.finalize(x->data(), std::vector<double>(m, 0.0).data(), std::vector<double>(n, 0.0).data(),
                 std::vector<double>(n, 0.0).data());
    summary.wall_time_s = seconds_since(start);
    return summary;
  }

 private:
  SlsqpOptions slsqp_;
};

}  // namespace

std::unique_ptr<Solver> make_slsqp_solver(SlsqpOptions options) {
  return std::make_unique<SlsqpSolver>(options);
}
std::unique_ptr<Solver> make_slsqp_solver() { return make_slsqp_solver(SlsqpOptions{}); }

std::string nlopt_library_version() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}

}  // namespace dtmpc
