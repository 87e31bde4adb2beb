#pragma once
// The driving objectives of paper Section V-C/V-D, per trajectory support
// point: J_total = J_drive + J_comf + J_coll + J_mpcc (eq:cost_decision_theoretic).
// Units: speeds m/s, accelerations m/s^2, jerk m/s^3, positions m.

#include <cmath>

#include "dtmpc/costs/cost_templates.h"
#include "dtmpc/safety/chance_constraints.h"

namespace dtmpc {

/// eq:cost_driving_terms — J_drive = J_asym(v) around v_des, with
/// v_des = 0.9 v_limit (`desired_speed_fraction`).
struct DriveCost {
  double speed_limit_mps = 13.89;
  double desired_speed_fraction = 0.9;
  double weight = 1.0;
  double desired_speed_mps() const { return desired_speed_fraction * speed_limit_mps; }

  bool operator==(const DriveCost&) const = default;
};
template <typename T>
T drive_cost(const T& v, const DriveCost& c) {
  return asymmetric_term(v, c.desired_speed_mps(), c.weight);
}
/// J_drive below v_des: the Cauchy branch of its J_asym.
inline CauchyBranch drive_cost_cauchy_branch(const DriveCost& c) {
  return asymmetric_term_cauchy_branch(c.desired_speed_mps(), c.weight);
}

/// Finite-difference jerk j_i = (a_i - a_{i-1}) / t_s [m/s^3] (Section V-C).
template <typename T>
T jerk(const T& a, const T& a_prev, double t_s) {
  return (a - a_prev) / t_s;
}

/// eq:cost_comfort_terms — value terms (desired value 0) and range terms on the
/// longitudinal acceleration a, the lateral acceleration a_lat (from the
/// vehicle model) and the jerk j.
struct ComfortCost {
  double weight_accel = 1.0;
  double weight_lat_accel = 1.0;
  double weight_jerk = 1.0;
  double accel_range_mps2[2] = {-3.0, 2.0};
  double lat_accel_range_mps2[2] = {-3.0, 3.0};
  double jerk_range_mps3[2] = {-3.0, 3.0};
  double weight_range = 10.0;

  bool operator==(const ComfortCost&) const = default;
};
template <typename T>
T comfort_cost(const T& a, const T& a_lat, const T& j, const ComfortCost& c) {
  return value_term(a, 0.0, c.weight_accel) + value_term(a_lat, 0.0, c.weight_lat_accel) +
         value_term(j, 0.0, c.weight_jerk) +
         range_term(a, c.accel_range_mps2[0], c.accel_range_mps2[1], c.weight_range) +
         range_term(a_lat, c.lat_accel_range_mps2[0], c.lat_accel_range_mps2[1], c.weight_range) +
         range_term(j, c.jerk_range_mps3[0], c.jerk_range_mps3[1], c.weight_range);
}

/// The cumulative-distribution factor of J_coll as printed in Section V-C:
///   1 + erf(Delta / sqrt(2 lambda)),  i.e. 2 Phi(Delta / sqrt(lambda)),
/// for an offset Delta [m] and a projected variance lambda [m^2].
template <typename T>
T collision_cdf_factor(const T& delta, double variance) {
  using std::erf;
  return constant<T>(1.0) + erf(delta / std::sqrt(2.0 * variance));
}

/// Probability that a Gaussian offset with mean `delta` [m] and variance
/// `variance` [m^2] falls within +-`half_extent` [m], written with the paper's
/// factor: P = (F(delta + h) - F(delta - h)) / 2.
///
/// The printed J_coll uses the one-sided factor, which is monotone in Delta
/// and would reward being on one side of an object only; dtmpc uses this
/// two-sided difference of the same factors (the probability of overlap), so
/// the cost peaks where ego and object overlap and vanishes on either side.
template <typename T>
T overlap_probability(const T& delta, double half_extent, double variance) {
  return 0.5 * (collision_cdf_factor(delta + half_extent, variance) -
                collision_cdf_factor(delta - half_extent, variance));
}

/// One scene object as seen by J_coll at one support point: its position
/// projected onto the ego route (s_o, d_o) and the projected variances
/// lambda_lon(Sigma_o), lambda_lat(Sigma_o) of eq:projection.
struct CollisionCostObject {
  double s_m = 0.0;
  double d_m = 0.0;
  double variance_lon_m2 = 1.0;
  double variance_lat_m2 = 1.0;
  double half_extent_lon_m = 4.5;  ///< (ego length + object length) / 2
  double half_extent_lat_m = 1.8;  ///< (ego width + object width) / 2
  /// An object the ego follows in its lane (it cannot be passed): the
  /// longitudinal factor is the paper's one-sided CDF instead of the overlap.
  bool followed = false;
  double standstill_gap_m = kDefaultStandstillGapM;  ///< s_min, for followed objects
};

/// The longitudinal factor of J_coll for offset `delta` = s - s_o [m]:
///  - a followed object: the paper's factor (1 + erf(x / sqrt(2 lambda))) / 2 at
///    x = delta + half_extent + s_min, the probability that the ego's front is
///    less than s_min behind the object's rear; it rises monotonically as the
///    ego closes in, so no local optimum lies in "passing through" the object;
///  - any other object: overlap_probability(delta, half_extent, lambda).
template <typename T>
T longitudinal_collision_probability(const T& delta, const CollisionCostObject& ob) {
  if (ob.followed) {
    return 0.5 * collision_cdf_factor(delta + (ob.half_extent_lon_m + ob.standstill_gap_m),
                                      ob.variance_lon_m2);
  }
  return overlap_probability(delta, ob.half_extent_lon_m, ob.variance_lon_m2);
}

/// The lateral factor of J_coll for offset `delta` = d - d_o [m]: the overlap probability, except
/// for a followed object (ahead in the ego lane, which the ego cannot pass), whose factor is 1:
/// moving sideways within the lane does not lower the risk of running into the vehicle ahead (the
/// follow-drive chance constraint keeps the ego behind it), and an overlap factor would pull the
/// ego towards the edge of its corridor behind every lead.
template <typename T>
T lateral_collision_probability(const T& delta, const CollisionCostObject& ob) {
  if (ob.followed) return constant<T>(1.0);
  return overlap_probability(delta, ob.half_extent_lat_m, ob.variance_lat_m2);
}

/// J_coll at one support point — w_coll sum_o P_lon,o P_lat,o with the
/// longitudinal and lateral factors above, evaluated at the ego's projected
/// position (s, d) on the route.
template <typename T>
T collision_cost(const T& s, const T& d, const CollisionCostObject* objects, int num_objects,
                 double weight) {
  T sum = constant<T>(0.0);
  for (int o = 0; o < num_objects; ++o) {
    const CollisionCostObject& ob = objects[o];
    sum += longitudinal_collision_probability(s - ob.s_m, ob) *
           lateral_collision_probability(d - ob.d_m, ob);
  }
  return weight * sum;
}

/// eq:cost_mpcc_terms — J_mpcc = J_val(e_lon) + J_val(e_lat) + J_val(s_dot),
/// with desired values 0, 0 and the desired progress speed.
struct MpccCost {
  double weight_e_lon = 1.0;
  double weight_e_lat = 10.0;
  double weight_progress = 0.1;
  double desired_progress_mps = 12.5;

  bool operator==(const MpccCost&) const = default;
};
template <typename T>
T mpcc_cost(const T& e_lon, const T& e_lat, const T& s_dot, const MpccCost& c) {
  return value_term(e_lon, 0.0, c.weight_e_lon) + value_term(e_lat, 0.0, c.weight_e_lat) +
         value_term(s_dot, c.desired_progress_mps, c.weight_progress);
}

}  // namespace dtmpc
