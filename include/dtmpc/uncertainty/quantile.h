#pragma once
// The standard normal quantile phi^-1 used by every chance constraint
// (paper eq:cumulative_distribution_func).

#include <cmath>
#include <stdexcept>

#include "dtmpc/core/scalar.h"

namespace dtmpc {

/// Standard normal quantile phi^-1(p) for p in (0, 1).
///
/// Method (documented approximation, full double precision): P. J. Acklam's
/// rational approximation (relative error < 1.15e-9) followed by one Halley
/// step on Phi(x) - p with Phi(x) = erfc(-x / sqrt 2) / 2, which brings the
/// error to ~1e-15. Templated so that derivatives with respect to p follow
/// from Jets (d phi^-1 / dp = 1 / pdf(phi^-1(p))).
/// Throws std::domain_error for p outside (0, 1).
template <typename T>
T standard_normal_quantile(const T& p) {
  using std::erfc;
  using std::exp;
  using std::log;
  using std::sqrt;
  const double pv = value_of(p);
  if (!(pv > 0.0 && pv < 1.0)) {
    throw std::domain_error("standard_normal_quantile: p must lie in (0, 1)");
  }
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  T x;
  if (pv < kLow) {
    const T q = sqrt(-2.0 * log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (pv <= 1.0 - kLow) {
    const T q = p - 0.5;
    const T r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const T q = sqrt(-2.0 * log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley refinement step.
  const double kSqrt2Pi = 2.50662827463100050242;
  const T e = 0.5 * erfc(-x / std::sqrt(2.0)) - p;
  const T u = e * kSqrt2Pi * exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

/// eq:cumulative_distribution_func — the chance-constraint quantile
/// phi^-1(1 - alpha) = sqrt(2) erf^-1(1 - 2 alpha) for a risk alpha in (0, 1).
template <typename T>
T chance_quantile(const T& alpha) {
  return standard_normal_quantile(constant<T>(1.0) - alpha);
}

}  // namespace dtmpc
