// Chance constraints on the Z-plan stop position (dtmpc/safety/chance_constraints.h).

#include "dtmpc/safety/chance_constraints.h"

#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "dtmpc/uncertainty/quantile.h"

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;

const double kQ95 = chance_quantile(0.05);  // 1.6449

// Ego uncertainty with only position noise: the constraint is then
// quadratic in the speed and has a closed-form root.
StopUncertainty position_noise_only(double decel, double sigma_s) {
  StopUncertainty u;
  u.decel_mps2 = decel;
  u.sigma_decel_mps2 = 0.0;
  u.sigma_v_mps = 0.0;
  u.sigma_s_m = sigma_s;
  return u;
}

// The stop-position variance of Lemma 1 + Lemma 2, written out independently.
double stop_variance(double v, const StopUncertainty& u) {
  const double a = u.decel_mps2;
  return u.sigma_s_m * u.sigma_s_m + std::pow(v / a * u.sigma_v_mps, 2) +
         std::pow(v * v / (2.0 * a * a) * u.sigma_decel_mps2, 2);
}

// Root of an increasing function on [lo, hi] by bisection to the last bit.
double bisect(const std::function<double(double)>& g, double lo, double hi) {
  EXPECT_LT(g(lo), 0.0);
  EXPECT_GT(g(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Asserts g(v) <= 0 just below the root and g(v) > 0 just above it, and
// |g(root)| is tiny: the sign change sits exactly at `root`.
void ExpectSignChangeAt(const std::function<double(double)>& g, double root) {
  EXPECT_NEAR(g(root), 0.0, 1e-9) << "root " << root;
  EXPECT_LT(g(root * (1.0 - 1e-7)), 0.0) << "just below " << root;
  EXPECT_GT(g(root * (1.0 + 1e-7)), 0.0) << "just above " << root;
}

TEST(StopPosition, MeanAndVarianceFollowLemma1AndLemma2) {
  const StopUncertainty u{8.0, 0.5, 0.3, 0.2};  // a, sigma_a, sigma_s, sigma_v
  EXPECT_DOUBLE_EQ(stop_position(5.0, 10.0, u), 11.25);
  EXPECT_NEAR(stop_position_variance(10.0, u), 0.09 + 0.0625 + 0.152587890625, 1e-15);
  EXPECT_NEAR(stop_position_variance(7.0, u), stop_variance(7.0, u), 1e-15);
}

TEST(GaussianChanceConstraint, IsMeanPlusQuantileSigmaMinusThreshold) {
  EXPECT_DOUBLE_EQ(gaussian_chance_constraint(3.0, 4.0, 1.5, 5.0), 3.0 + 2.0 * 1.5 - 5.0);
  EXPECT_DOUBLE_EQ(gaussian_chance_constraint(3.0, 0.0, 1.5, 5.0), -2.0);
}

TEST(VisibilityChanceConstraint, ChangesSignAtClosedFormSpeedWithoutSpeedAndDecelNoise) {
  // g = s0 + v^2 / (2 a) + s_min + q sigma_s - s_vis = 0 at
  // v* = sqrt(2 a (s_vis - s_min - s0 - q sigma_s)).
  const StopUncertainty ego = position_noise_only(8.0, 0.3);
  const double s0 = 2.0, s_vis = 40.0, s_min = 2.5;
  const double v_star = std::sqrt(2.0 * 8.0 * (s_vis - s_min - s0 - kQ95 * 0.3));
  ExpectSignChangeAt(
      [&](double v) { return visibility_chance_constraint(s0, v, ego, s_vis, s_min, kQ95); },
      v_star);
  // The margin at standstill is the visible distance left after s_min and q sigma_s.
  EXPECT_NEAR(visibility_chance_constraint(s0, 0.0, ego, s_vis, s_min, kQ95),
              -(s_vis - s_min - s0 - kQ95 * 0.3), 1e-12);
}

TEST(VisibilityChanceConstraint, ChangesSignAtIndependentBisectionRootWithFullNoise) {
  const StopUncertainty ego;  // all sigmas nonzero
  const double s0 = 2.0, s_vis = 40.0, s_min = 2.5;
  const double root = bisect(
      [&](double v) {
        return s0 + v * v / (2.0 * ego.decel_mps2) + s_min +
               kQ95 * std::sqrt(stop_variance(v, ego)) - s_vis;
      },
      0.0, 50.0);
  ExpectSignChangeAt(
      [&](double v) { return visibility_chance_constraint(s0, v, ego, s_vis, s_min, kQ95); }, root);
  // The speed noise costs speed compared to the position-only root.
  EXPECT_LT(root, std::sqrt(2.0 * ego.decel_mps2 * (s_vis - s_min - s0 - kQ95 * ego.sigma_s_m)));
}

TEST(YieldChanceConstraint, ChangesSignAtClosedFormSpeedBeforeTheMergePoint) {
  const StopUncertainty ego = position_noise_only(6.0, 0.5);
  const double s0 = -3.0, s_mp = 30.0, s_min = 1.0;
  const double q = chance_quantile(0.01);
  const double v_star = std::sqrt(2.0 * 6.0 * (s_mp - s_min - s0 - q * 0.5));
  ExpectSignChangeAt([&](double v) { return yield_chance_constraint(s0, v, ego, s_mp, s_min, q); },
                     v_star);
}

TEST(YieldChanceConstraint, ChangesSignAtIndependentBisectionRootWithFullNoise) {
  StopUncertainty ego;
  ego.sigma_v_mps = 0.5;
  ego.sigma_decel_mps2 = 1.0;
  const double s0 = 0.0, s_mp = 25.0, s_min = 1.0;
  const double root = bisect(
      [&](double v) {
        return s0 + v * v / (2.0 * ego.decel_mps2) + s_min +
               kQ95 * std::sqrt(stop_variance(v, ego)) - s_mp;
      },
      0.0, 50.0);
  ExpectSignChangeAt(
      [&](double v) { return yield_chance_constraint(s0, v, ego, s_mp, s_min, kQ95); }, root);
}

TEST(FollowDriveChanceConstraint, ChangesSignAtClosedFormEgoSpeed) {
  // g = s0 + v0^2 / (2 a0) - sk - vk^2 / (2 ak) + s_min + q sqrt(sigma_s0^2 + sigma_sk^2) = 0 at
  // v0* = sqrt(2 a0 (sk + vk^2 / (2 ak) - s0 - s_min - q sqrt(sigma_s0^2 + sigma_sk^2))).
  const StopUncertainty ego = position_noise_only(8.0, 0.3);
  const StopUncertainty lead = position_noise_only(6.0, 0.4);
  const double s0 = 0.0, sk = 20.0, vk = 12.0, s_min = 3.0;
  const double v_star =
      std::sqrt(2.0 * 8.0 * (sk + vk * vk / 12.0 - s0 - s_min - kQ95 * std::hypot(0.3, 0.4)));
  ExpectSignChangeAt(
      [&](double v0) {
        return follow_drive_chance_constraint(s0, v0, ego, sk, vk, lead, s_min, kQ95);
      },
      v_star);
}

TEST(FollowDriveChanceConstraint, ChangesSignAtIndependentBisectionRootWithFullNoise) {
  const StopUncertainty ego;
  StopUncertainty lead;
  lead.decel_mps2 = 7.0;
  lead.sigma_v_mps = 0.6;
  lead.sigma_s_m = 0.8;
  const double s0 = 1.0, sk = 18.0, vk = 9.0, s_min = 2.0;
  const double root = bisect(
      [&](double v0) {
        const double delta =
            s0 + v0 * v0 / (2.0 * ego.decel_mps2) - sk - vk * vk / (2.0 * lead.decel_mps2);
        return delta + s_min + kQ95 * std::sqrt(stop_variance(v0, ego) + stop_variance(vk, lead));
      },
      0.0, 50.0);
  ExpectSignChangeAt(
      [&](double v0) {
        return follow_drive_chance_constraint(s0, v0, ego, sk, vk, lead, s_min, kQ95);
      },
      root);
  // A faster lead vehicle allows a faster ego.
  EXPECT_LT(follow_drive_chance_constraint(s0, root, ego, sk, vk + 1.0, lead, s_min, kQ95), 0.0);
}

TEST(RequiredDistance, MatchesClosedFormWhenOncomingIsFaster) {
  // vk t_dec - |a| t_dec^2 / 2 + v0 t_hw with t_dec = (vk - v0) / |a|
  //   = (vk^2 - v0^2) / (2 |a|) + v0 t_hw.
  EXPECT_NEAR(required_distance(5.0, 15.0, 2.0), 200.0 / 4.0 + 10.0, 1e-12);
  EXPECT_NEAR(required_distance(0.0, 13.89, 3.0), 13.89 * 13.89 / 6.0, 1e-12);
  EXPECT_NEAR(required_distance(5.0, 15.0, 2.0, 1.5), 50.0 + 7.5, 1e-12);
  // The paper's printed form with a signed deceleration a_cft = -2 m/s^2.
  const double a_cft = -2.0, t_dec = (15.0 - 5.0) / std::abs(a_cft);
  EXPECT_NEAR(required_distance(5.0, 15.0, 2.0), 15.0 * t_dec + 0.5 * a_cft * t_dec * t_dec + 10.0,
              1e-12);
}

TEST(RequiredDistance, ClampsToHeadwayDistanceWhenOncomingIsNotFaster) {
  EXPECT_DOUBLE_EQ(required_distance(10.0, 8.0, 2.0), 20.0);
  EXPECT_DOUBLE_EQ(required_distance(10.0, 10.0, 2.0), 20.0);
  EXPECT_DOUBLE_EQ(required_distance(10.0, 0.0, 2.0, 3.0), 30.0);
  // Continuous at vk = v0, with a kink: the slope in vk is 0 below and
  // (vk + v0) / (2 |a|) -> v0 / |a| = 5 above.
  EXPECT_NEAR(required_distance(10.0, 10.0 + 1e-9, 2.0), 20.0 + 5e-9, 1e-12);
  EXPECT_EQ(required_distance(10.0, 10.0 - 1e-9, 2.0), 20.0);
}

TEST(YieldRequired, SwitchesExactlyAtTheRequiredDistance) {
  const double v0 = 4.0, v_max = 13.89, a_cft = 2.5;
  const double s_req = required_distance(v0, v_max, a_cft);
  EXPECT_FALSE(yield_required(s_req, v0, v_max, a_cft));
  EXPECT_TRUE(yield_required(std::nextafter(s_req, 0.0), v0, v_max, a_cft));
  EXPECT_FALSE(yield_required(s_req + 1.0, v0, v_max, a_cft));
  EXPECT_TRUE(yield_required(0.0, v0, v_max, a_cft));
  // Headway is passed through.
  const double s_req_1s = required_distance(v0, v_max, a_cft, 1.0);
  EXPECT_TRUE(yield_required(std::nextafter(s_req_1s, 0.0), v0, v_max, a_cft, 1.0));
  EXPECT_FALSE(yield_required(s_req_1s, v0, v_max, a_cft, 1.0));
}

TEST(CanYieldComfortably, SwitchesWhereRequiredDecelerationEqualsComfortDeceleration) {
  // v^2 / (2 d) = 100 / 50 = 2 = a_cft exactly at d = 25.
  EXPECT_TRUE(can_yield_comfortably(25.0, 10.0, 2.0));
  EXPECT_FALSE(can_yield_comfortably(std::nextafter(25.0, 0.0), 10.0, 2.0));
  EXPECT_TRUE(can_yield_comfortably(30.0, 10.0, 2.0));
  EXPECT_FALSE(can_yield_comfortably(10.0, 10.0, 2.0));
  // At or past the stop line only a standing vehicle yields.
  EXPECT_TRUE(can_yield_comfortably(0.0, 0.0, 2.0));
  EXPECT_FALSE(can_yield_comfortably(0.0, 0.1, 2.0));
  EXPECT_FALSE(can_yield_comfortably(-1.0, 5.0, 2.0));
}

TEST(ChanceConstraints, JetDerivativesMatchCentralDifferences) {
  const StopUncertainty ego;
  StopUncertainty lead;
  lead.decel_mps2 = 6.5;
  lead.sigma_v_mps = 0.4;
  const auto stop_mean = [&]<typename T>(const T* in, T* out) {
    out[0] = stop_position(in[0], in[1], ego);
  };
  const auto stop_var = [&]<typename T>(const T* in, T* out) {
    out[0] = stop_position_variance(in[0], ego);
  };
  const auto gaussian = [&]<typename T>(const T* in, T* out) {
    out[0] = gaussian_chance_constraint(in[0], in[1], kQ95, in[2]);
  };
  const auto follow = [&]<typename T>(const T* in, T* out) {
    out[0] = follow_drive_chance_constraint(in[0], in[1], ego, in[2], in[3], lead, 2.0, kQ95);
  };
  const auto visibility = [&]<typename T>(const T* in, T* out) {
    out[0] = visibility_chance_constraint(in[0], in[1], ego, 40.0, 2.5, kQ95);
  };
  const auto yield = [&]<typename T>(const T* in, T* out) {
    out[0] = yield_chance_constraint(in[0], in[1], ego, 30.0, 1.0, kQ95);
  };
  const auto required = [&]<typename T>(const T* in, T* out) {
    out[0] = required_distance(in[0], in[1], 2.5, 2.0);
  };
  for (const auto& x : {std::array{0.0, 10.0}, std::array{-7.0, 2.5}, std::array{12.0, 17.0}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(stop_mean, x));
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(visibility, x));
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(yield, x));
  }
  for (double v : {0.5, 8.0, 20.0}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(stop_var, std::array{v}));
  }
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(gaussian, std::array{3.0, 0.8, 5.0}));
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(follow, std::array{0.0, 10.0, 20.0, 8.0}));
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(follow, std::array{5.0, 3.0, 9.0, 15.0}));
  // required_distance on both sides of the clamp at vk = v0.
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(required, std::array{5.0, 15.0}));
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(required, std::array{10.0, 8.0}));
}

TEST(ChanceConstraints, JetDerivativesMatchClosedForms) {
  using J = ceres::Jet<double, 2>;
  const StopUncertainty ego = position_noise_only(8.0, 0.3);
  // d g_vis / d s0 = 1, d g_vis / d v0 = v0 / a when only sigma_s is nonzero.
  const J g = visibility_chance_constraint(J(2.0, 0), J(10.0, 1), ego, 40.0, 2.5, kQ95);
  EXPECT_DOUBLE_EQ(g.v[0], 1.0);
  EXPECT_DOUBLE_EQ(g.v[1], 10.0 / 8.0);
  // d S_req / d vk = vk / |a| and d S_req / d v0 = -v0 / |a| + t_hw for vk > v0;
  // d S_req / d v0 = t_hw and d S_req / d vk = 0 under the clamp.
  const J s = required_distance(J(5.0, 0), J(15.0, 1), 2.0);
  EXPECT_DOUBLE_EQ(s.v[0], -2.5 + 2.0);
  EXPECT_DOUBLE_EQ(s.v[1], 7.5);
  const J c = required_distance(J(10.0, 0), J(8.0, 1), 2.0);
  EXPECT_DOUBLE_EQ(c.v[0], 2.0);
  EXPECT_DOUBLE_EQ(c.v[1], 0.0);
}

}  // namespace
}  // namespace dtmpc
