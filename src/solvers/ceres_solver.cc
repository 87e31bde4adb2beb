// Ceres backend: Levenberg-Marquardt on an Nlp's least-squares form
// (ocp/least_squares_form.h) inside an augmented-Lagrangian (PHR) outer loop.
// Its OCP transcription is LeastSquaresOcpNlp (ocp/least_squares_ocp.h).
//
// Each constraint row becomes a residual of the augmented Lagrangian with
// penalty rho and multiplier estimate mu:
//   equality  g = u :     r = sqrt(rho) (g - u + mu / rho),         mu += rho (g - u)
//   g <= u, l <= g :      r = sqrt(rho) max(0, g - u + mu / rho),   mu = max(0, mu + rho (g - u))
//                         (and the same with l - g for lower bounds);
//   soft rows (weight w), the exact penalty w max(0, g - u) (and
//   w max(0, l - g)): the same residual per finite bound under a Huber loss
//   with delta = w / sqrt(rho), i.e. the Moreau envelope of the exact
//   penalty, with mu = clamp(mu + rho (g - u), 0, w).
// After every inner solve the multipliers are updated and rho grows by
// CeresOptions::penalty_growth unless the hard violation fell by
// CeresOptions::violation_decrease. The run succeeds only when the inner
// solve converged, every hard row is within SolverOptions::constraint_tolerance
// and every soft row either holds or has a saturated multiplier (the exact
// penalty prefers violating it). A run that ends violating is never usable:
// kInfeasible when rho reached its ceiling, kTimeLimit or kMaxIterations when
// a budget ran out first.
//
// Variable bounds are augmented-Lagrangian rows by default
// (CeresOptions::bounds_as_constraints) or Ceres parameter bounds; either way
// the final point is projected onto them.
// SolverOptions::max_iterations bounds the inner iterations of all outer
// iterations together; the time budget is max_solver_time_in_seconds of each
// inner solve plus a check in the outer loop (kIterations mode: the iteration
// budget caps the inner iterations instead and no clock is read).
//
// The raw status is the TerminationType of the last inner solve; the message
// adds the outer loop's outcome. Costs and violations in the summary are the
// backend's own; `dtmpc compare` and the planner judge the plan with
// evaluate_plan().

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <ceres/ceres.h>
#include <ceres/version.h>

#include "dtmpc/ocp/least_squares_form.h"
#include "dtmpc/ocp/least_squares_ocp.h"
#include "dtmpc/solver_options/backend_options.h"
#include "dtmpc/solvers/solver.h"

#include "solve_start.h"

namespace dtmpc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kMaxMultiplier = 1e12;

/// Penalty and multiplier estimates shared by the cost functions.
struct AugmentedLagrangian {
  double rho = 10.0;
  std::vector<std::vector<double>> mu_upper;  ///< per block and row (equalities: lambda)
  std::vector<std::vector<double>> mu_lower;
  std::vector<double> soft_delta;  ///< Huber delta w / sqrt(rho) per block
};

/// Copies parameter values into a contiguous local vector.
void gather(double const* const* parameters, int k, double* x) {
  for (int i = 0; i < k; ++i) x[i] = parameters[i][0];
}
/// Column i of a row-major (R x K) Jacobian into Ceres' per-parameter blocks.
void scatter(const double* jac, int R, int K, double** jacobians) {
  for (int i = 0; i < K; ++i) {
    if (jacobians[i] == nullptr) continue;
    for (int r = 0; r < R; ++r) jacobians[i][r] = jac[r * K + i];
  }
}

class ResidualCost final : public ceres::CostFunction {
 public:
  explicit ResidualCost(const LeastSquaresForm::ResidualBlock& b) : b_(b) {
    set_num_residuals(b.num_residuals);
    mutable_parameter_block_sizes()->assign(b.variables.size(), 1);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int K = static_cast<int>(b_.variables.size());
    std::vector<double> x(K);
    gather(parameters, K, x.data());
    if (jacobians == nullptr) return b_.eval(x.data(), residuals, nullptr);
    std::vector<double> jac(static_cast<size_t>(b_.num_residuals) * K);
    if (!b_.eval(x.data(), residuals, jac.data())) return false;
    scatter(jac.data(), b_.num_residuals, K, jacobians);
    return true;
  }

 private:
  const LeastSquaresForm::ResidualBlock& b_;
};

/// The rows of one hard constraint block as augmented-Lagrangian residuals.
class ConstraintCost final : public ceres::CostFunction {
 public:
  enum class Side { kEquality, kUpper, kLower };
  struct Residual {
    int row;
    Side side;
  };
  ConstraintCost(const LeastSquaresForm::ConstraintBlock& b, int index,
                 const AugmentedLagrangian& al)
      : b_(b), index_(index), al_(al) {
    for (int r = 0; r < static_cast<int>(b.lower.size()); ++r) {
      const bool lo = std::isfinite(b.lower[r]);
      const bool hi = std::isfinite(b.upper[r]);
      if (lo && hi && b.lower[r] == b.upper[r]) {
        residuals_.push_back({r, Side::kEquality});
        continue;
      }
      if (hi) residuals_.push_back({r, Side::kUpper});
      if (lo) residuals_.push_back({r, Side::kLower});
    }
    set_num_residuals(static_cast<int>(residuals_.size()));
    mutable_parameter_block_sizes()->assign(b.variables.size(), 1);
  }
  bool empty() const { return residuals_.empty(); }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int K = static_cast<int>(b_.variables.size());
    const int R = static_cast<int>(b_.lower.size());
    std::vector<double> x(K), g(R), jac(jacobians ? static_cast<size_t>(R) * K : 0);
    gather(parameters, K, x.data());
    if (!b_.eval(x.data(), g.data(), jacobians ? jac.data() : nullptr)) return false;
    const double s = std::sqrt(al_.rho);
    const std::vector<double>& mu_u = al_.mu_upper[index_];
    const std::vector<double>& mu_l = al_.mu_lower[index_];
    const int num = static_cast<int>(residuals_.size());
    std::vector<double> out_jac(jacobians ? static_cast<size_t>(num) * K : 0, 0.0);
    for (int k = 0; k < num; ++k) {
      const int r = residuals_[k].row;
      double t = 0.0, sign = 1.0;
      switch (residuals_[k].side) {
        case Side::kEquality:
          t = g[r] - b_.upper[r] + mu_u[r] / al_.rho;
          break;
        case Side::kUpper:
          t = std::max(0.0, g[r] - b_.upper[r] + mu_u[r] / al_.rho);
          break;
        case Side::kLower:
          t = std::max(0.0, b_.lower[r] - g[r] + mu_l[r] / al_.rho);
          sign = -1.0;
          break;
      }
      residuals[k] = s * t;
      const bool active = residuals_[k].side == Side::kEquality || t > 0.0;
      if (jacobians && active) {
        for (int j = 0; j < K; ++j) out_jac[k * K + j] = sign * s * jac[r * K + j];
      }
    }
    if (jacobians) scatter(out_jac.data(), num, K, jacobians);
    return true;
  }

 private:
  const LeastSquaresForm::ConstraintBlock& b_;
  int index_;
  const AugmentedLagrangian& al_;
  std::vector<Residual> residuals_;
};

/// One bound of one row of a soft block: sqrt(rho) max(0, g - u + mu / rho)
/// (upper) or sqrt(rho) max(0, l - g + mu / rho) (lower), under SoftRowLoss.
class SoftRowCost final : public ceres::CostFunction {
 public:
  SoftRowCost(const LeastSquaresForm::ConstraintBlock& b, int index, int row, bool upper,
              const AugmentedLagrangian& al)
      : b_(b), index_(index), row_(row), upper_(upper), al_(al) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->assign(b.variables.size(), 1);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int K = static_cast<int>(b_.variables.size());
    const int R = static_cast<int>(b_.lower.size());
    std::vector<double> x(K), g(R), jac(jacobians ? static_cast<size_t>(R) * K : 0);
    gather(parameters, K, x.data());
    if (!b_.eval(x.data(), g.data(), jacobians ? jac.data() : nullptr)) return false;
    const double s = std::sqrt(al_.rho);
    const double sign = upper_ ? 1.0 : -1.0;
    const double mu = upper_ ? al_.mu_upper[index_][row_] : al_.mu_lower[index_][row_];
    const double t = (upper_ ? g[row_] - b_.upper[row_] : b_.lower[row_] - g[row_]) + mu / al_.rho;
    residuals[0] = s * std::max(0.0, t);
    if (jacobians) {
      std::vector<double> row(K, 0.0);
      if (t > 0.0) {
        for (int j = 0; j < K; ++j) row[j] = sign * s * jac[row_ * K + j];
      }
      scatter(row.data(), 1, K, jacobians);
    }
    return true;
  }

 private:
  const LeastSquaresForm::ConstraintBlock& b_;
  int index_;
  int row_;
  bool upper_;
  const AugmentedLagrangian& al_;
};

/// ceres::HuberLoss with a delta that the outer loop changes with rho.
class SoftRowLoss final : public ceres::LossFunction {
 public:
  explicit SoftRowLoss(const double* delta) : delta_(delta) {}
  void Evaluate(double s, double rho[3]) const override {
    const double a = *delta_;
    const double b = a * a;
    if (s > b) {
      const double r = std::sqrt(s);
      rho[0] = 2.0 * a * r - b;
      rho[1] = std::max(std::numeric_limits<double>::min(), a / r);
      rho[2] = -rho[1] / (2.0 * s);
    } else {
      rho[0] = s;
      rho[1] = 1.0;
      rho[2] = 0.0;
    }
  }

 private:
  const double* delta_;
};

enum class Outcome { kConverged, kOutOfTime, kOutOfIterations, kOuterLimit, kPenaltyLimit };

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kConverged:
      return "converged";
    case Outcome::kOutOfTime:
      return "time budget spent";
    case Outcome::kOutOfIterations:
      return "iteration limit";
    case Outcome::kOuterLimit:
      return "outer-iteration limit";
    case Outcome::kPenaltyLimit:
      return "penalty at its ceiling, still violating";
  }
  return "unknown";
}

/// The one mapping from Ceres' termination type (of the last inner solve) and
/// the outer loop's outcome to SolveStatus.
SolveStatus map_status(ceres::TerminationType t, Outcome o) {
  switch (t) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      switch (o) {
        case Outcome::kConverged:
          return SolveStatus::kSuccess;
        case Outcome::kPenaltyLimit:
          return SolveStatus::kInfeasible;
        case Outcome::kOutOfTime:
          return SolveStatus::kTimeLimit;
        case Outcome::kOutOfIterations:
        case Outcome::kOuterLimit:
          return SolveStatus::kMaxIterations;
      }
      return SolveStatus::kMaxIterations;
    case ceres::NO_CONVERGENCE:
      return o == Outcome::kOutOfTime ? SolveStatus::kTimeLimit : SolveStatus::kMaxIterations;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
      return SolveStatus::kNumericalError;
  }
  return SolveStatus::kNumericalError;
}

struct Measure {
  double hard = 0.0;          ///< max violation of the hard rows
  double soft = 0.0;          ///< max violation of the soft rows
  bool soft_settled = true;   ///< every soft row holds or has a saturated multiplier
  double penalty_cost = 0.0;  ///< sum_c w_c sum_r max(0, g - u) of the soft rows
  bool finite = true;
};

class CeresSolver final : public Solver {
 public:
  explicit CeresSolver(CeresOptions options) : ceres_(std::move(options)) {}
  std::string name() const override { return "ceres"; }

  std::unique_ptr<OcpTranscription> transcribe(const OcpProblem& problem) const override {
    return std::make_unique<LeastSquaresOcpNlp>(
        problem, ceres_.curvature_residuals ? CostResiduals::kCurvature : CostResiduals::kValue);
  }

  SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) override {
    const auto start = Clock::now();
    SolveSummary summary;
    if (!internal::start_solve("ceres", nlp, options, x, &summary)) return summary;
    const int n = nlp.num_variables();
    const int m = nlp.num_constraints();
    const LeastSquaresForm* form = nlp.least_squares_form();
    if (form == nullptr) {
      summary.status = SolveStatus::kInvalidProblem;
      summary.message = "ceres: '" + nlp.name() +
                        "' has no least-squares form (Nlp::least_squares_form); the Ceres "
                        "backend only solves objectives given as residuals";
      return summary;
    }
    std::string error = form->validate(n);
    if (!error.empty()) {
      summary.status = SolveStatus::kInvalidProblem;
      summary.message = "ceres: invalid least-squares form: " + error;
      return summary;
    }
    if (internal::budget_is_zero(options, &summary)) return summary;
    std::vector<double> x_l(n), x_u(n), g_l(m), g_u(m);
    nlp.get_bounds(x_l.data(), x_u.data(), g_l.data(), g_u.data());
    std::vector<double>& p = *x;  // Ceres' parameter blocks point into *x
    for (int i = 0; i < n; ++i) p[i] = std::clamp(p[i], x_l[i], x_u[i]);

    AugmentedLagrangian al;
    al.rho = ceres_.initial_penalty;
    // The constraint blocks: the form's, then (bounds_as_constraints) one
    // hard block per bounded variable, g = x_v.
    std::vector<LeastSquaresForm::ConstraintBlock> bound_blocks;
    std::vector<char> in_blocks(n, 0);
    for (const auto& b : form->residuals)
      for (int v : b.variables) in_blocks[v] = 1;
    for (const auto& b : form->constraints)
      for (int v : b.variables) in_blocks[v] = 1;
    if (ceres_.bounds_as_constraints) {
      for (int v = 0; v < n; ++v) {
        if (!in_blocks[v] || (!std::isfinite(x_l[v]) && !std::isfinite(x_u[v]))) continue;
        bound_blocks.push_back(
            {{v}, {x_l[v]}, {x_u[v]}, 0.0, [](const double* x, double* g, double* jac) {
               g[0] = x[0];
               if (jac) jac[0] = 1.0;
               return true;
             }});
      }
    }
    std::vector<const LeastSquaresForm::ConstraintBlock*> cons;
    for (const auto& b : form->constraints) cons.push_back(&b);
    for (const auto& b : bound_blocks) cons.push_back(&b);
    const int nc = static_cast<int>(cons.size());
    al.mu_upper.resize(nc);
    al.mu_lower.resize(nc);
    al.soft_delta.assign(nc, 0.0);
    for (int c = 0; c < nc; ++c) {
      al.mu_upper[c].assign(cons[c]->lower.size(), 0.0);
      al.mu_lower[c].assign(cons[c]->lower.size(), 0.0);
    }
    auto set_deltas = [&] {
      for (int c = 0; c < nc; ++c) {
        al.soft_delta[c] = cons[c]->soft_weight / std::sqrt(al.rho);
      }
    };
    set_deltas();

    // The Ceres problem is built once; the outer loop only changes `al`.
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    std::vector<std::unique_ptr<ceres::LossFunction>> losses;
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    std::vector<char> used(n, 0);
    auto blocks = [&](const std::vector<int>& vars) {
      std::vector<double*> ptrs;
      for (int v : vars) {
        ptrs.push_back(&p[v]);
        used[v] = 1;
      }
      return ptrs;
    };
    for (const LeastSquaresForm::ResidualBlock& b : form->residuals) {
      costs.push_back(std::make_unique<ResidualCost>(b));
      ceres::LossFunction* loss = nullptr;
      if (b.loss == LeastSquaresForm::Loss::kCauchy) {
        losses.push_back(std::make_unique<ceres::ScaledLoss>(new ceres::CauchyLoss(1.0),
                                                             b.loss_scale, ceres::TAKE_OWNERSHIP));
        loss = losses.back().get();
      }
      problem.AddResidualBlock(costs.back().get(), loss, blocks(b.variables));
    }
    for (int c = 0; c < nc; ++c) {
      const LeastSquaresForm::ConstraintBlock& b = *cons[c];
      if (b.soft_weight > 0.0) {
        losses.push_back(std::make_unique<SoftRowLoss>(&al.soft_delta[c]));
        for (int r = 0; r < static_cast<int>(b.lower.size()); ++r) {
          for (const bool upper : {true, false}) {
            if (!std::isfinite(upper ? b.upper[r] : b.lower[r])) continue;
            costs.push_back(std::make_unique<SoftRowCost>(b, c, r, upper, al));
            problem.AddResidualBlock(costs.back().get(), losses.back().get(), blocks(b.variables));
          }
        }
        continue;
      }
      auto cost = std::make_unique<ConstraintCost>(b, c, al);
      if (cost->empty()) continue;
      costs.push_back(std::move(cost));
      problem.AddResidualBlock(costs.back().get(), nullptr, blocks(b.variables));
    }
    for (int v = 0; v < n && !ceres_.bounds_as_constraints; ++v) {
      if (!used[v]) continue;
      if (std::isfinite(x_l[v])) problem.SetParameterLowerBound(&p[v], 0, x_l[v]);
      if (std::isfinite(x_u[v])) problem.SetParameterUpperBound(&p[v], 0, x_u[v]);
    }

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = linear_solver(n);
    so.num_threads = 1;
    so.logging_type = options.print_level > 0 ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    so.minimizer_progress_to_stdout = options.print_level > 0;
    so.function_tolerance = ceres_.function_tolerance;
    so.gradient_tolerance = ceres_.gradient_tolerance;
    so.parameter_tolerance = ceres_.parameter_tolerance;
    if (!so.IsValid(&error)) {
      summary.status = SolveStatus::kInvalidProblem;
      summary.message = "ceres options: " + error;
      return summary;
    }

    ceres::TerminationType last = ceres::CONVERGENCE;
    std::string last_message = "no residual blocks";
    Outcome outcome = Outcome::kOuterLimit;
    Measure meas = measure(cons, al, p.data(), options.constraint_tolerance, false);
    double previous = meas.hard;
    int iterations = 0;
    int outer = 0;
    if (problem.NumResiduals() == 0) {
      outcome =
          meas.hard <= options.constraint_tolerance ? Outcome::kConverged : Outcome::kPenaltyLimit;
    }
    // kIterations mode: no clock; the inner iterations of all outer
    // iterations together are capped by the iteration budget.
    const internal::Budget budget = internal::budget_of(options);
    while (problem.NumResiduals() > 0) {
      if (outer >= ceres_.max_outer_iterations) {
        outcome = Outcome::kOuterLimit;
        break;
      }
      const double remaining = budget.seconds - seconds_since(start);
      if (remaining <= 0.0) {
        outcome = Outcome::kOutOfTime;
        break;
      }
      if (iterations >= budget.iterations) {
        outcome = budget.iterations_are_budget ? Outcome::kOutOfTime : Outcome::kOutOfIterations;
        break;
      }
      so.max_solver_time_in_seconds = std::min(remaining, 1e9);
      so.max_num_iterations = budget.iterations - iterations;
      ceres::Solver::Summary cs;
      ceres::Solve(so, &problem, &cs);
      ++outer;
      iterations += cs.num_successful_steps + cs.num_unsuccessful_steps;
      summary.function_time_s += std::max(0.0, cs.residual_evaluation_time_in_seconds);
      summary.derivative_time_s += std::max(0.0, cs.jacobian_evaluation_time_in_seconds);
      summary.jacobian_evaluations += std::max(0, cs.num_jacobian_evaluations);
      last = cs.termination_type;
      last_message = cs.message;
      if (last == ceres::FAILURE || last == ceres::USER_FAILURE) break;
      meas = measure(cons, al, p.data(), options.constraint_tolerance, true);
      if (!meas.finite) {
        last = ceres::FAILURE;
        last_message = "non-finite constraint value at the inner solution";
        break;
      }
      // Judged where the answer will be: projected onto the variable bounds
      // (bound rows hold to the tolerance only; projecting moves the other rows).
      std::vector<double> projected(p);
      for (int i = 0; i < n; ++i) projected[i] = std::clamp(projected[i], x_l[i], x_u[i]);
      const Measure at = measure(cons, al, projected.data(), options.constraint_tolerance, false);
      const bool feasible =
          at.finite && at.hard <= options.constraint_tolerance && meas.soft_settled;
      if (last == ceres::NO_CONVERGENCE) {
        // Ceres ran into its iteration limit or its time limit
        // (max_solver_time_in_seconds, measured from its own start).
        const int inner = cs.num_successful_steps + cs.num_unsuccessful_steps;
        const bool timed_out =
            options.deterministic()
                ? budget.iterations_are_budget && iterations >= budget.iterations
                : inner < so.max_num_iterations && (seconds_since(start) >= options.time_budget_s ||
                                                    cs.message.find("time") != std::string::npos);
        outcome = timed_out ? Outcome::kOutOfTime : Outcome::kOutOfIterations;
        break;
      }
      if (feasible) {
        outcome = Outcome::kConverged;
        break;
      }
      if (meas.hard > ceres_.violation_decrease * previous) {
        if (al.rho >= ceres_.max_penalty) {
          outcome = Outcome::kPenaltyLimit;
          break;
        }
        al.rho = std::min(ceres_.max_penalty, al.rho * ceres_.penalty_growth);
        set_deltas();
      }
      previous = meas.hard;
    }

    // Bounds held as constraints are met to the tolerance; the answer is
    // projected onto them (the evaluator then sees the projected plan).
    for (int i = 0; i < n; ++i) p[i] = std::clamp(p[i], x_l[i], x_u[i]);
    // Report: the objective of the exact-penalty problem at the final point.
    meas = measure(cons, al, p.data(), options.constraint_tolerance, false);
    summary.objective = objective(*form, p.data()) + meas.penalty_cost;
    summary.max_constraint_violation = meas.hard;
    summary.iterations = iterations;
    summary.raw_status = static_cast<int>(last);
    summary.raw_status_name = ceres::TerminationTypeToString(last);
    summary.status = map_status(last, outcome);
    std::ostringstream msg;
    msg << "Ceres: " << summary.raw_status_name << " (" << last_message
        << "); augmented Lagrangian: " << outcome_name(outcome) << " after " << outer
        << " outer iterations, rho " << al.rho << ", hard violation " << meas.hard
        << ", soft violation " << meas.soft;
    summary.message = msg.str();
    nlp.finalize(p.data(), std::vector<double>(m, 0.0).data(), std::vector<double>(n, 0.0).data(),
                 std::vector<double>(n, 0.0).data());
    summary.wall_time_s = seconds_since(start);
    return summary;
  }

 private:
  ceres::LinearSolverType linear_solver(int n) const {
    if (ceres_.linear_solver == "dense_qr") return ceres::DENSE_QR;
    const bool sparse = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                        ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
    if (ceres_.linear_solver == "sparse_normal_cholesky" && sparse) {
      return ceres::SPARSE_NORMAL_CHOLESKY;
    }
    return n > 50 && sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  }

  /// Violations at x; with `update`, also the multiplier step of the outer loop.
  static Measure measure(const std::vector<const LeastSquaresForm::ConstraintBlock*>& cons,
                         AugmentedLagrangian& al, const double* p, double tol, bool update) {
    Measure out;
    std::vector<double> xl, g;
    for (int c = 0; c < static_cast<int>(cons.size()); ++c) {
      const LeastSquaresForm::ConstraintBlock& b = *cons[c];
      xl.resize(b.variables.size());
      for (size_t i = 0; i < b.variables.size(); ++i) xl[i] = p[b.variables[i]];
      g.resize(b.lower.size());
      if (!b.eval(xl.data(), g.data(), nullptr)) {
        out.finite = false;
        out.hard = kInfinity;
        continue;
      }
      for (int r = 0; r < static_cast<int>(g.size()); ++r) {
        double& mu_u = al.mu_upper[c][r];
        double& mu_l = al.mu_lower[c][r];
        const double up = g[r] - b.upper[r];
        const double lo = b.lower[r] - g[r];
        if (b.soft_weight > 0.0) {
          const double w = b.soft_weight;
          for (const bool upper : {true, false}) {
            const double v = upper ? up : lo;
            if (!std::isfinite(upper ? b.upper[r] : b.lower[r])) continue;
            double& m = upper ? mu_u : mu_l;
            const double next = std::clamp(m + al.rho * v, 0.0, w);
            out.soft = std::max(out.soft, v);
            out.penalty_cost += w * std::max(0.0, v);
            if (v > tol && next < w * (1.0 - 1e-9)) out.soft_settled = false;
            if (update) m = next;
          }
          continue;
        }
        out.hard = std::max({out.hard, up, lo});
        if (!update) continue;
        const bool eq = std::isfinite(b.lower[r]) && b.lower[r] == b.upper[r];
        if (eq) {
          mu_u = std::clamp(mu_u + al.rho * up, -kMaxMultiplier, kMaxMultiplier);
        } else {
          if (std::isfinite(b.upper[r])) mu_u = std::clamp(mu_u + al.rho * up, 0.0, kMaxMultiplier);
          if (std::isfinite(b.lower[r])) mu_l = std::clamp(mu_l + al.rho * lo, 0.0, kMaxMultiplier);
        }
      }
    }
    out.soft = std::max(out.soft, 0.0);
    return out;
  }

  /// sum_b 1/2 loss_b(||r_b||^2) at x.
  static double objective(const LeastSquaresForm& form, const double* p) {
    double f = 0.0;
    std::vector<double> xl, r;
    for (const LeastSquaresForm::ResidualBlock& b : form.residuals) {
      xl.resize(b.variables.size());
      for (size_t i = 0; i < b.variables.size(); ++i) xl[i] = p[b.variables[i]];
      r.resize(b.num_residuals);
      if (!b.eval(xl.data(), r.data(), nullptr)) return kInfinity;
      double s = 0.0;
      for (double v : r) s += v * v;
      f += b.loss == LeastSquaresForm::Loss::kCauchy ? 0.5 * b.loss_scale * std::log1p(s) : 0.5 * s;
    }
    return f;
  }

  CeresOptions ceres_;
};

}  // namespace

std::unique_ptr<Solver> make_ceres_solver(CeresOptions options) {
  return std::make_unique<CeresSolver>(std::move(options));
}
std::unique_ptr<Solver> make_ceres_solver() { return make_ceres_solver(CeresOptions{}); }

std::string ceres_library_version() { return CERES_VERSION_STRING; }

}  // namespace dtmpc
