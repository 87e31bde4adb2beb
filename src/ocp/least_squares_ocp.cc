#include "dtmpc/ocp/least_squares_ocp.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "dtmpc/ocp/block.h"
#include "dtmpc/ocp/weighted_cost.h"

namespace dtmpc {
namespace {

/// A block with its fixed locals filled in and its free locals mapped to the
/// (unique) variables of the least-squares block.
struct BoundBlock {
  const Block* block = nullptr;
  std::vector<double> z0;  // values of the fixed locals
  std::vector<int> local;  // block local -> index into `variables`, -1 when fixed
  std::vector<int> variables;

  void fill(const double* x, double* z) const {
    for (size_t j = 0; j < local.size(); ++j) z[j] = local[j] >= 0 ? x[local[j]] : z0[j];
  }
  /// jac (R x |variables|) from the block Jacobian bj (R x K); duplicates add up.
  void map_jacobian(const double* bj, double* jac) const {
    const int K = block->num_vars();
    const int R = block->num_outputs();
    const int nv = static_cast<int>(variables.size());
    std::fill(jac, jac + R * nv, 0.0);
    for (int r = 0; r < R; ++r) {
      for (int j = 0; j < K; ++j) {
        if (local[j] >= 0) jac[r * nv + local[j]] += bj[r * K + j];
      }
    }
  }
};

std::shared_ptr<BoundBlock> bind_block(const OcpProblem& p, const Block& block,
                                       const std::vector<int>& sources) {
  auto b = std::make_shared<BoundBlock>();
  b->block = &block;
  for (int src : sources) {
    const int v = p.variable_id[src];
    b->z0.push_back(p.storage[src]);
    if (v < 0) {
      b->local.push_back(-1);
      continue;
    }
    auto it = std::find(b->variables.begin(), b->variables.end(), v);
    if (it == b->variables.end()) {
      b->variables.push_back(v);
      it = b->variables.end() - 1;
    }
    b->local.push_back(static_cast<int>(it - b->variables.begin()));
  }
  return b;
}

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

/// Where a value residual is evaluated: everywhere, or only where the
/// block's local `local` is >= `split` (zero below).
struct Above {
  int local = 0;
  double split = 0.0;
};

/// r = sqrt(2 w J) of a cost block (J >= 0), restricted to `above` if set.
LeastSquaresForm::Eval value_residual(std::shared_ptr<BoundBlock> b, double w,
                                      std::optional<Above> above) {
  return [b, w, above](const double* x, double* r, double* jac) {
    double z[kMaxBlockVars], J = 0.0, bj[kMaxBlockVars];
    b->fill(x, z);
    const int nv = static_cast<int>(b->variables.size());
    if (above && z[above->local] < above->split) {
      r[0] = 0.0;
      if (jac) std::fill(jac, jac + nv, 0.0);
      return true;
    }
    if (jac == nullptr) {
      b->block->value(z, &J);
      r[0] = std::sqrt(2.0 * w * std::max(J, 0.0));
      return std::isfinite(r[0]);
    }
    b->block->jacobian(z, &J, bj);
    r[0] = std::sqrt(2.0 * w * std::max(J, 0.0));
    // d sqrt(2 w J) = w dJ / r; at J = 0 (inside a range term) the slope is 0.
    for (int j = 0; j < b->block->num_vars(); ++j) bj[j] = r[0] > 0.0 ? w * bj[j] / r[0] : 0.0;
    b->map_jacobian(bj, jac);
    return std::isfinite(r[0]) && all_finite(jac, nv);
  };
}

/// r = (sqrt(2 w J), 0, ..., 0) with a Jacobian whose first row is the exact
/// derivative of sqrt(2 w J) and whose other rows L' complete its Gram matrix
/// to the positive semidefinite part of the block Hessian w d^2 J:
///   J_r' J_r = j1 j1' + L L' = j1 j1' + psd(w H - j1 j1').
/// The cost and the gradient J_r' r = w dJ are exact; only the model's
/// curvature differs from the rank-one Gauss-Newton model of sqrt(2 w J).
LeastSquaresForm::Eval curvature_residual(std::shared_ptr<BoundBlock> b, double w) {
  return [b, w](const double* x, double* r, double* jac) {
    const int nv = static_cast<int>(b->variables.size());
    double z[kMaxBlockVars], J = 0.0, bj[kMaxBlockVars];
    b->fill(x, z);
    std::fill(r, r + 1 + nv, 0.0);
    if (jac == nullptr) {
      b->block->value(z, &J);
      r[0] = std::sqrt(2.0 * w * std::max(J, 0.0));
      return std::isfinite(r[0]);
    }
    b->block->jacobian(z, &J, bj);
    r[0] = std::sqrt(2.0 * w * std::max(J, 0.0));
    Eigen::VectorXd j1 = Eigen::VectorXd::Zero(nv);
    for (int j = 0; j < b->block->num_vars(); ++j) {
      if (b->local[j] >= 0 && r[0] > 0.0) j1(b->local[j]) += w * bj[j] / r[0];
    }
    const int knl = b->block->num_nonlinear();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nv, nv);
    if (knl > 0) {
      double h[kMaxBlockVars * kMaxBlockVars];
      b->block->hessian(z, &w, h);
      for (int a = 0; a < knl; ++a) {
        const int la = b->local[b->block->nonlinear()[a]];
        if (la < 0) continue;
        for (int c = 0; c < knl; ++c) {
          const int lc = b->local[b->block->nonlinear()[c]];
          if (lc >= 0) M(la, lc) += h[a * knl + c];
        }
      }
    }
    M -= j1 * j1.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
        jac, 1 + nv, nv);
    out.row(0) = j1.transpose();
    for (int k = 0; k < nv; ++k) {
      const double lambda = eig.eigenvalues()(k);
      out.row(1 + k) = std::sqrt(std::max(lambda, 0.0)) * eig.eigenvectors().col(k).transpose();
    }
    return std::isfinite(r[0]) && all_finite(jac, (1 + nv) * nv);
  };
}

LeastSquaresForm::Eval constraint_eval(std::shared_ptr<BoundBlock> b) {
  return [b](const double* x, double* g, double* jac) {
    double z[kMaxBlockVars], bj[kMaxBlockOutputs * kMaxBlockVars];
    b->fill(x, z);
    const int R = b->block->num_outputs();
    if (jac == nullptr) {
      b->block->value(z, g);
      return all_finite(g, R);
    }
    b->block->jacobian(z, g, bj);
    b->map_jacobian(bj, jac);
    return all_finite(g, R) && all_finite(jac, R * static_cast<int>(b->variables.size()));
  };
}

}  // namespace

LeastSquaresOcpNlp::LeastSquaresOcpNlp(const OcpProblem& problem, CostResiduals residuals)
    : problem_(problem), ms_(problem, MultipleShootingNlp::SoftRows::kHard) {
  const OcpProblem& p = problem_;
  // The terms of the weighted objective (ocp/weighted_cost.h) that read a
  // variable, each with its weight w_t.
  const WeightedCost cost(p, WeightedCost::Terms::kWithFreeLocal);
  for (int t = 0; t < cost.size(); ++t) {
    const CostTerm& term = cost.term(t);
    std::shared_ptr<BoundBlock> b = bind_block(p, *term.block, term.sources);
    const std::optional<LocalCauchyBranch>& cauchy = term.block->cauchy_branch();
    if (cauchy && b->local[cauchy->local] >= 0) {
      // The block's own value above the split; below it the declared Cauchy
      // loss, 1/2 w loss_scale log(1 + r^2) of r = min(0, z - split).
      const int v = b->local[cauchy->local];
      const double split = cauchy->branch.split;
      LeastSquaresForm::ResidualBlock above{
          b->variables, 1, LeastSquaresForm::Loss::kTrivial, 1.0,
          value_residual(b, term.weight, Above{cauchy->local, split})};
      LeastSquaresForm::ResidualBlock below{{b->variables[v]},
                                            1,
                                            LeastSquaresForm::Loss::kCauchy,
                                            term.weight * cauchy->branch.loss_scale,
                                            [split](const double* x, double* r, double* jac) {
                                              r[0] = std::min(0.0, x[0] - split);
                                              if (jac) jac[0] = x[0] < split ? 1.0 : 0.0;
                                              return std::isfinite(r[0]);
                                            }};
      form_.residuals.push_back(std::move(above));
      form_.residuals.push_back(std::move(below));
      continue;
    }
    if (residuals == CostResiduals::kCurvature) {
      form_.residuals.push_back({b->variables, 1 + static_cast<int>(b->variables.size()),
                                 LeastSquaresForm::Loss::kTrivial, 1.0,
                                 curvature_residual(b, term.weight)});
      continue;
    }
    form_.residuals.push_back({b->variables, 1, LeastSquaresForm::Loss::kTrivial, 1.0,
                               value_residual(b, term.weight, std::nullopt)});
  }
  for (const ConstraintTerm& term : p.constraints) {
    std::shared_ptr<BoundBlock> b = bind_block(p, *term.block, term.sources);
    if (b->variables.empty()) continue;
    LeastSquaresForm::ConstraintBlock c;
    c.variables = b->variables;
    c.lower = term.lower;
    c.upper = term.upper;
    c.soft_weight = term.soft ? p.options.safety_slack_weight : 0.0;
    c.eval = constraint_eval(b);
    form_.constraints.push_back(std::move(c));
  }
  const std::string error = form_.validate(ms_.num_variables());
  if (!error.empty()) throw std::logic_error("least squares transcription: " + error);
}

}  // namespace dtmpc
