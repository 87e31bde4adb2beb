#pragma once
// Chance constraints on the stop position of the full-braking fallback, the
// Z-plan (paper Section IV-B/C). Every function returns g with the convention
// g <= 0 <=> the constraint holds; -g is the margin in metres.
//
// Units: positions along the route s [m], speeds [m/s], decelerations as
// positive magnitudes [m/s^2]. `quantile` is phi^-1(1 - alpha), see
// chance_quantile() in dtmpc/uncertainty/quantile.h.

#include <algorithm>
#include <cmath>

#include "dtmpc/core/scalar.h"
#include "dtmpc/uncertainty/braking.h"

namespace dtmpc {

/// Default s_min [m], the standstill gap every stop constraint and the
/// followed-object factor of J_coll keep (OcpOptions::standstill_gap_m sets
/// it per run; scenarios/defaults.json mirrors it).
inline constexpr double kDefaultStandstillGapM = 1.0;

/// Gaussian model of one vehicle's stop position under full braking
/// (Lemma 1 and Lemma 2): measurement noise on position, speed and on the
/// achievable full-braking deceleration.
struct StopUncertainty {
  double decel_mps2 = 9.5;        ///< full-braking deceleration a > 0 [m/s^2]
  double sigma_decel_mps2 = 0.5;  ///< sigma_a [m/s^2]
  double sigma_s_m = 0.2;         ///< sigma_s of the position along the route [m]
  double sigma_v_mps = 0.1;       ///< sigma_v [m/s]

  bool operator==(const StopUncertainty&) const = default;
};

/// Mean of the stop position F_stop(s, v, a) [m] under `u` (Lemma 2).
template <typename T>
T stop_position(const T& s, const T& v, const StopUncertainty& u) {
  return stop_distance(s, v, constant<T>(u.decel_mps2));
}

/// Variance of the stop position [m^2] under `u` (Lemma 1 and Lemma 2).
template <typename T>
T stop_position_variance(const T& v, const StopUncertainty& u) {
  return stop_distance_variance(v, constant<T>(u.decel_mps2), u.sigma_s_m, u.sigma_v_mps,
                                u.sigma_decel_mps2);
}

/// eq:cumulative_distribution_func — deterministic equivalent of
/// P(z <= theta) >= 1 - alpha for z ~ N(mean, variance):
///   g = mean + sqrt(variance) phi^-1(1 - alpha) - theta <= 0.
/// A zero variance (perfect perception, a standing ego) gives the
/// deterministic constraint mean - theta with a finite derivative (sqrt's
/// derivative is unbounded at 0, and 0 * inf would poison every Jet).
template <typename T>
T gaussian_chance_constraint(const T& mean, const T& variance, double quantile, const T& theta) {
  using std::sqrt;
  if (!(value_of(variance) > 0.0)) return mean - theta;
  return mean + sqrt(variance) * quantile - theta;
}

/// eq:chance_constraints_braking_delta (follow drive) — the ego's stop position
/// must stay s_min behind the stop position of the vehicle ahead if it brakes
/// fully now, with probability 1 - alpha:
///   P(s_stop,0 - s_stop,k + s_min <= 0) >= 1 - alpha,
///   sigma_Dstop^2 = sigma_stop,0^2 + sigma_stop,k^2.
/// `s0` is the ego's front and `sk` the rear of the vehicle ahead, both along
/// the ego route [m]; the caller accounts for vehicle lengths.
template <typename T>
T follow_drive_chance_constraint(const T& s0, const T& v0, const StopUncertainty& ego, const T& sk,
                                 const T& vk, const StopUncertainty& lead, double s_min,
                                 double quantile) {
  const T delta_stop = stop_position(s0, v0, ego) - stop_position(sk, vk, lead);
  const T variance = stop_position_variance(v0, ego) + stop_position_variance(vk, lead);
  return gaussian_chance_constraint(delta_stop + s_min, variance, quantile, constant<T>(0.0));
}

/// eq:chance_constraints_braking (limited visibility) — the ego must be able to
/// stop s_min before the end of the visible free distance `s_vis` [m, along
/// the route]:  P(s_stop - s_vis + s_min <= 0) >= 1 - alpha.
template <typename T>
T visibility_chance_constraint(const T& s0, const T& v0, const StopUncertainty& ego, double s_vis,
                               double s_min, double quantile) {
  return gaussian_chance_constraint(stop_position(s0, v0, ego) + s_min,
                                    stop_position_variance(v0, ego), quantile, constant<T>(s_vis));
}

/// eq:intersection_required_deceleration — the distance S_req [m] an oncoming
/// vehicle at speed `vk` needs to either pass or decelerate comfortably to the
/// ego speed `v0` while keeping the time headway `t_hw` [s] (2 s in the paper):
///   S_req = vk t_dec - 1/2 |a_cft| t_dec^2 + v0 t_hw,  t_dec = (vk - v0) / |a_cft|.
/// The paper writes +1/2 a_cft t_dec^2 with a signed (negative) a_cft; here
/// `comfort_decel_mps2` is the magnitude |a_cft| > 0. For vk <= v0 no
/// deceleration is needed and t_dec is clamped to 0 (S_req = v0 t_hw).
template <typename T>
T required_distance(const T& v0, const T& vk, double comfort_decel_mps2, double t_hw_s = 2.0) {
  T t_dec = (vk - v0) / comfort_decel_mps2;
  if (value_of(t_dec) < 0.0) t_dec = constant<T>(0.0);
  return vk * t_dec - 0.5 * comfort_decel_mps2 * t_dec * t_dec + v0 * t_hw_s;
}

/// The yield rule of Section IV-C3: the ego must yield (indicator 1_yield = 1)
/// while the visible distance along the intersecting route `s_vis_cross` [m,
/// measured from the merge point] is shorter than S_req(v0, v_max, a_cft).
inline bool yield_required(double s_vis_cross, double v0, double v_max, double comfort_decel_mps2,
                           double t_hw_s = 2.0) {
  return s_vis_cross < required_distance(v0, v_max, comfort_decel_mps2, t_hw_s);
}

/// eq:chance_constraints_braking_MP_general (yield intersection) — the ego must
/// be able to stop s_min before the merge point `s_mp` [m, along the ego route]:
///   P(s_stop - s_MP + s_min <= 0 | 1_yield = 1) >= 1 - alpha.
template <typename T>
T yield_chance_constraint(const T& s0, const T& v0, const StopUncertainty& ego, double s_mp,
                          double s_min, double quantile) {
  return gaussian_chance_constraint(stop_position(s0, v0, ego) + s_min,
                                    stop_position_variance(v0, ego), quantile, constant<T>(s_mp));
}

/// Right-of-way intersections (Section IV-C4): whether an oncoming vehicle
/// `distance_to_stop_m` [m] before its stop line at speed `v` [m/s] can still
/// stop there with at most the comfortable deceleration. When it cannot, its
/// intention to yield is unclear and the ego keeps the stop constraint
/// eq:chance_constraints_braking_MP_general active.
inline bool can_yield_comfortably(double distance_to_stop_m, double v, double comfort_decel_mps2) {
  if (distance_to_stop_m <= 0.0) return v <= 0.0;
  return v * v / (2.0 * distance_to_stop_m) <= comfort_decel_mps2;
}

}  // namespace dtmpc
