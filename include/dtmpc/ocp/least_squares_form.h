#pragma once
// The least-squares form of an Nlp: what a Gauss-Newton / Levenberg-Marquardt
// backend (Ceres) needs instead of a scalar objective.
//
//   min  sum_b 1/2 loss_b(||r_b(x_{I_b})||^2)                  residual blocks
//      + sum_{c soft} w_c sum_r [max(0, g_cr - u_cr) + max(0, l_cr - g_cr)]
//                                                           exact penalties
//   s.t. l_c <= g_c(x_{I_c}) <= u_c                     hard constraint blocks
//        x_l <= x <= x_u                                the Nlp's variable bounds
//
// over the Nlp's own variables (I_b, I_c: the few variables a block reads,
// without repetition). loss_b is the identity (kTrivial) or the Cauchy loss
// s -> loss_scale * log(1 + s) (kCauchy). Soft blocks are the exact-penalty
// rows that other transcriptions write with one slack per finite bound
// (ocp/multiple_shooting.h), so both forms have the same minimisers.
//
// Each block's `eval` writes its outputs and, when `jac` is not null, the
// row-major Jacobian (outputs x variables) with respect to its own variables;
// it returns false when a value is not finite.

#include <functional>
#include <string>
#include <vector>

namespace dtmpc {

struct LeastSquaresForm {
  using Eval = std::function<bool(const double* x, double* out, double* jac)>;
  enum class Loss { kTrivial, kCauchy };

  struct ResidualBlock {
    std::vector<int> variables;
    int num_residuals = 0;
    Loss loss = Loss::kTrivial;
    double loss_scale = 1.0;  ///< kCauchy: cost 1/2 loss_scale log(1 + ||r||^2)
    Eval eval;
  };
  struct ConstraintBlock {
    std::vector<int> variables;
    std::vector<double> lower, upper;  ///< per row; +-kInfinity when absent
    double soft_weight = 0.0;          ///< > 0: exact penalty with this weight
    Eval eval;
  };

  std::vector<ResidualBlock> residuals;
  std::vector<ConstraintBlock> constraints;

  /// Empty when consistent with `num_variables`, otherwise what is wrong.
  std::string validate(int num_variables) const;
};

}  // namespace dtmpc
