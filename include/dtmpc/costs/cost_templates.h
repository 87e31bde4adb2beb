#pragma once
// The three cost-term templates of paper Section V-C. Each returns the cost of
// one scalar sample; the caller sums over the horizon (J(p) = sum_i J(p_i)).

#include <cmath>

#include "dtmpc/core/scalar.h"

namespace dtmpc {

/// Value term J_val(x) = w ||x* - x||^2: penalises deviation from `x_star`.
template <typename T>
T value_term(const T& x, double x_star, double weight) {
  const T e = x_star - x;
  return weight * e * e;
}

/// Range term J_ran(x): zero inside [lower, upper], w ||x - x+||^2 above,
/// w ||x- - x||^2 below. C^1 at the bounds; the branch is taken on the value.
template <typename T>
T range_term(const T& x, double lower, double upper, double weight) {
  const double xv = value_of(x);
  if (xv > upper) {
    const T e = x - upper;
    return weight * e * e;
  }
  if (xv < lower) {
    const T e = lower - x;
    return weight * e * e;
  }
  return constant<T>(0.0);
}

/// Asymmetric term J_asym(x) around `x_star`: w ||x - x*||^2 for x >= x*, the
/// tolerant Cauchy loss w log(1 + ||x - x*||^2) below. Both branches have the
/// same value, slope (0) and curvature (2w) at x*, so the term is C^2.
template <typename T>
T asymmetric_term(const T& x, double x_star, double weight) {
  using std::log;
  const T e = x - x_star;
  if (value_of(x) >= x_star) return weight * e * e;
  return weight * log(constant<T>(1.0) + e * e);
}

/// A term's branch that is the Cauchy loss of a scalar residual: where
/// x < `split`, the term equals 1/2 loss_scale log(1 + (x - split)^2), i.e.
/// rho(r^2) / 2 with rho(s) = loss_scale log(1 + s) and r = x - split.
/// Least-squares backends minimise such a branch under their robust loss.
struct CauchyBranch {
  double split = 0.0;
  double loss_scale = 1.0;
};

/// J_asym's tolerant branch below `x_star` as a CauchyBranch:
/// w log(1 + (x - x*)^2) = 1/2 (2 w) log(1 + (x - x*)^2).
inline CauchyBranch asymmetric_term_cauchy_branch(double x_star, double weight) {
  return {x_star, 2.0 * weight};
}

}  // namespace dtmpc
