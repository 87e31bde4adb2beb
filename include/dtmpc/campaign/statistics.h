#pragma once
// Statistics of a campaign's outcome counts.

#include <array>
#include <vector>

#include "dtmpc/core/percentile.h"  // percentile(), used with the intervals

namespace dtmpc {

/// Regularized incomplete beta function I_x(a, b) for a, b > 0 and x in
/// [0, 1] (continued fraction, Numerical Recipes 6.4), to ~1e-14.
double regularized_incomplete_beta(double x, double a, double b);

/// The x with I_x(a, b) = p, p in [0, 1] (bisection on the monotone I_x).
double inverse_regularized_incomplete_beta(double p, double a, double b);

/// Clopper-Pearson ("exact") two-sided interval [low, high] for a binomial
/// proportion with `successes` of `trials` at coverage 1 - `alpha`
/// (0.05 gives the 95 % interval):
///   low  = B^-1(alpha/2; k, n - k + 1)   (0 for k = 0),
///   high = B^-1(1 - alpha/2; k + 1, n - k) (1 for k = n).
/// Without trials the interval is [0, 1]. Throws std::invalid_argument for
/// k < 0, k > n or alpha outside (0, 1).
std::array<double, 2> clopper_pearson(int successes, int trials, double alpha = 0.05);

}  // namespace dtmpc
