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

}  // namespace dtmpc
