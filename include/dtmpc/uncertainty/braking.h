#pragma once
// Braking and stop distances with first-order Gaussian uncertainty
// (paper Section IV-A, Lemma 1 and Lemma 2).
//
// Units: positions and distances in m, speeds in m/s, decelerations as
// positive magnitudes in m/s^2, standard deviations in the unit of their
// variable. A deceleration of zero is a precondition violation (the braking
// distance is infinite); callers validate configured decelerations once.

#include "dtmpc/core/scalar.h"

namespace dtmpc {

/// eq:braking_dist — braking distance F_brake(v, a) = v^2 / (2 a) [m] of a
/// vehicle at speed `v` [m/s] braking with constant deceleration `a` > 0 [m/s^2].
template <typename T>
T braking_distance(const T& v, const T& a) {
  return v * v / (constant<T>(2.0) * a);
}

/// Lemma 1 — first-order variance of the braking distance [m^2] for
/// independent Gaussian errors on speed (`sigma_v` [m/s]) and deceleration
/// (`sigma_a` [m/s^2]):
///   sigma_brake^2 = (v / a)^2 sigma_v^2 + (v^2 / (2 a^2))^2 sigma_a^2.
template <typename T>
T braking_distance_variance(const T& v, const T& a, double sigma_v, double sigma_a) {
  const T dv = v / a;                                // d F_brake / d v
  const T da = -v * v / (constant<T>(2.0) * a * a);  // d F_brake / d a
  return dv * dv * (sigma_v * sigma_v) + da * da * (sigma_a * sigma_a);
}

/// Lemma 2 — stop position F_stop(s, v, a) = s + F_brake(v, a) [m].
template <typename T>
T stop_distance(const T& s, const T& v, const T& a) {
  return s + braking_distance(v, a);
}

/// Lemma 2 — variance of the stop position [m^2]:
///   sigma_stop^2 = sigma_s^2 + sigma_brake^2.
/// The lemma's proof sums the position error zeta_s and the braking-distance
/// error zeta_brake, so the first summand is sigma_s^2 (the printed statement
/// writes sigma_v^2; the Monte Carlo test in tests/uncertainty confirms sigma_s).
template <typename T>
T stop_distance_variance(const T& v, const T& a, double sigma_s, double sigma_v, double sigma_a) {
  return constant<T>(sigma_s * sigma_s) + braking_distance_variance(v, a, sigma_v, sigma_a);
}

}  // namespace dtmpc
