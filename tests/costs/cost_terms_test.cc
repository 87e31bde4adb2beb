// Driving, comfort, collision and MPCC cost terms (dtmpc/costs/cost_terms.h).

#include "dtmpc/costs/cost_terms.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;
using test::NestedJetMatchesFiniteDifferences;

// Phi(x), written independently of the code under test.
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(DriveCost, IsAsymmetricAroundNinetyPercentOfTheSpeedLimit) {
  DriveCost c;
  c.weight = 2.0;
  const double v_des = 0.9 * 13.89;
  EXPECT_DOUBLE_EQ(c.desired_speed_mps(), v_des);
  EXPECT_DOUBLE_EQ(drive_cost(v_des, c), 0.0);
  EXPECT_NEAR(drive_cost(15.0, c), 2.0 * (15.0 - v_des) * (15.0 - v_des), 1e-12);
  EXPECT_NEAR(drive_cost(10.0, c), 2.0 * std::log(1.0 + (10.0 - v_des) * (10.0 - v_des)), 1e-12);
}

TEST(DriveCost, CauchyBranchIsTheCostBelowTheDesiredSpeed) {
  DriveCost c;
  c.weight = 2.0;
  const CauchyBranch b = drive_cost_cauchy_branch(c);
  EXPECT_DOUBLE_EQ(b.split, c.desired_speed_mps());
  for (double v : {0.0, 4.0, 10.0, 12.4}) {
    EXPECT_NEAR(0.5 * b.loss_scale * std::log1p((v - b.split) * (v - b.split)), drive_cost(v, c),
                1e-12)
        << v;
  }
}

TEST(Jerk, IsBackwardDifferenceOfAcceleration) {
  EXPECT_DOUBLE_EQ(jerk(1.0, 0.5, 0.1), 5.0);
  EXPECT_DOUBLE_EQ(jerk(-2.0, 1.0, 0.2), -15.0);
}

TEST(ComfortCost, IsValueTermsInsideTheRanges) {
  ComfortCost c;        // weights 1, 1, w_j; ranges [-3, 2], [-3, 3], [-3, 3]
  c.weight_jerk = 0.1;  // explicit, so the test does not track the default
  EXPECT_NEAR(comfort_cost(1.0, 2.0, 0.5, c), 1.0 + 4.0 + 0.1 * 0.25, 1e-15);
  EXPECT_NEAR(comfort_cost(-3.0, -3.0, 3.0, c), 9.0 + 9.0 + 0.9, 1e-15);
  EXPECT_EQ(comfort_cost(0.0, 0.0, 0.0, c), 0.0);
}

TEST(ComfortCost, AddsRangeTermsOutsideEachRange) {
  ComfortCost c;  // weight_range 10
  c.weight_jerk = 0.1;
  // a = 2.5 exceeds its upper bound 2 by 0.5.
  EXPECT_NEAR(comfort_cost(2.5, 0.0, 0.0, c), 6.25 + 10.0 * 0.25, 1e-12);
  // a_lat = -4 is 1 below -3.
  EXPECT_NEAR(comfort_cost(0.0, -4.0, 0.0, c), 16.0 + 10.0, 1e-12);
  // j = 5 is 2 above 3.
  EXPECT_NEAR(comfort_cost(0.0, 0.0, 5.0, c), 0.1 * 25.0 + 10.0 * 4.0, 1e-12);
}

TEST(CollisionCdfFactor, IsTwiceTheNormalCdf) {
  const double var = 0.64;
  EXPECT_DOUBLE_EQ(collision_cdf_factor(0.0, var), 1.0);
  for (double delta : {-3.0, -0.4, 0.25, 1.0, 2.5}) {
    EXPECT_NEAR(collision_cdf_factor(delta, var), 2.0 * normal_cdf(delta / 0.8), 1e-15);
  }
  EXPECT_NEAR(collision_cdf_factor(0.8 * 1.6448536269514715, var), 1.9, 1e-14);
}

TEST(OverlapProbability, IsTheProbabilityOfTheOffsetWithinTheHalfExtent) {
  const double var = 0.25, h = 1.5;
  for (double delta : {-4.0, -1.5, -0.3, 0.0, 0.7, 2.0}) {
    // P(|delta + zeta| <= h) with zeta ~ N(0, var).
    const double p = normal_cdf((h - delta) / 0.5) - normal_cdf((-h - delta) / 0.5);
    EXPECT_NEAR(overlap_probability(delta, h, var), p, 1e-15) << "delta = " << delta;
    EXPECT_NEAR(overlap_probability(-delta, h, var), p, 1e-15);  // symmetric
  }
  // 95 % when h is 1.96 standard deviations; peaks at 0, vanishes on both sides.
  EXPECT_NEAR(overlap_probability(0.0, 0.5 * 1.9599639845400536, var), 0.95, 1e-14);
  EXPECT_GT(overlap_probability(0.0, h, var), overlap_probability(0.1, h, var));
  EXPECT_LT(overlap_probability(10.0, h, var), 1e-20);
  EXPECT_LT(overlap_probability(-10.0, h, var), 1e-20);
}

TEST(CollisionCost, SumsProductsOfLongitudinalAndLateralOverlap) {
  CollisionCostObject objects[2];
  objects[0].s_m = 20.0;
  objects[0].d_m = 0.5;
  objects[0].variance_lon_m2 = 4.0;
  objects[0].variance_lat_m2 = 0.25;
  objects[1].s_m = 35.0;
  objects[1].d_m = -3.0;
  objects[1].variance_lon_m2 = 1.0;
  objects[1].variance_lat_m2 = 0.5;
  objects[1].half_extent_lon_m = 3.0;
  objects[1].half_extent_lat_m = 1.0;
  const auto band = [](double delta, double h, double var) {
    const double sd = std::sqrt(var);
    return normal_cdf((delta + h) / sd) - normal_cdf((delta - h) / sd);
  };
  const double s = 22.0, d = -0.4, w = 5.0;
  const double expected = w * (band(s - 20.0, 4.5, 4.0) * band(d - 0.5, 1.8, 0.25) +
                               band(s - 35.0, 3.0, 1.0) * band(d + 3.0, 1.0, 0.5));
  EXPECT_NEAR(collision_cost(s, d, objects, 2, w), expected, 1e-14);
  EXPECT_EQ(collision_cost(s, d, objects, 0, w), 0.0);
  // Centred on an object with tiny variances the cost is the full weight.
  CollisionCostObject sharp;
  sharp.variance_lon_m2 = 1e-4;
  sharp.variance_lat_m2 = 1e-4;
  EXPECT_NEAR(collision_cost(0.0, 0.0, &sharp, 1, w), w, 1e-12);
}

TEST(CollisionCost, AFollowedObjectCostsTheSameAtEveryLateralOffset) {
  // The vehicle ahead in the ego lane: the longitudinal factor is the one-sided CDF of the gap
  // short of s_min, the lateral one 1 (dodging sideways within the lane lowers no risk).
  CollisionCostObject lead;
  lead.s_m = 30.0;
  lead.d_m = 0.4;
  lead.variance_lon_m2 = 0.5;
  lead.variance_lat_m2 = 0.3;
  lead.followed = true;
  const double w = 100.0;
  const double s = 24.0;
  const double expected =
      w * normal_cdf((s - 30.0 + lead.half_extent_lon_m + lead.standstill_gap_m) / std::sqrt(0.5));
  for (double d : {-1.5, 0.0, 0.4, 2.0}) {
    EXPECT_NEAR(collision_cost(s, d, &lead, 1, w), expected, 1e-12) << "d = " << d;
  }
  lead.followed = false;
  EXPECT_LT(collision_cost(s, 2.0, &lead, 1, w), collision_cost(s, 0.4, &lead, 1, w));
}

TEST(MpccCost, IsValueTermsOnErrorsAndProgress) {
  MpccCost c;             // weights 1, w_lat, 0.1; desired progress 12.5
  c.weight_e_lat = 10.0;  // explicit, so the test does not track the default
  EXPECT_NEAR(mpcc_cost(1.0, 2.0, 10.0, c), 1.0 + 40.0 + 0.1 * 6.25, 1e-13);
  EXPECT_EQ(mpcc_cost(0.0, 0.0, 12.5, c), 0.0);
}

TEST(CostTerms, JetDerivativesMatchCentralDifferences) {
  const DriveCost drive;
  const ComfortCost comfort;
  const MpccCost mpcc;
  const auto drive_f = [&]<typename T>(const T* in, T* out) { out[0] = drive_cost(in[0], drive); };
  const auto comfort_f = [&]<typename T>(const T* in, T* out) {
    out[0] = comfort_cost(in[0], in[1], in[2], comfort);
  };
  const auto jerk_f = []<typename T>(const T* in, T* out) { out[0] = jerk(in[0], in[1], 0.1); };
  const auto cdf_f = []<typename T>(const T* in, T* out) {
    out[0] = collision_cdf_factor(in[0], 0.64);
  };
  const auto overlap_f = []<typename T>(const T* in, T* out) {
    out[0] = overlap_probability(in[0], 1.5, 0.25);
  };
  const auto mpcc_f = [&]<typename T>(const T* in, T* out) {
    out[0] = mpcc_cost(in[0], in[1], in[2], mpcc);
  };
  // Both sides of v_des = 12.501.
  for (double v : {3.0, 12.0, 13.0, 20.0}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(drive_f, std::array{v})) << "v = " << v;
  }
  // Inside all ranges, and outside each range on either side (off the kinks).
  for (const auto& x : {std::array{0.5, -1.0, 2.0}, std::array{2.6, 0.0, 0.0},
                        std::array{-3.5, 3.4, -4.0}, std::array{1.0, -5.0, 4.0}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(comfort_f, x));
  }
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(jerk_f, std::array{1.0, -0.5}));
  for (double delta : {-2.0, 0.0, 0.3, 1.7}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(cdf_f, std::array{delta}));
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(overlap_f, std::array{delta}));
  }
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(mpcc_f, std::array{0.3, -0.2, 11.0}));
}

// Two objects, used by the first- and second-derivative checks of J_coll.
struct TwoObjects {
  CollisionCostObject o[2];
  TwoObjects() {
    o[0].s_m = 20.0;
    o[0].d_m = 0.5;
    o[0].variance_lon_m2 = 4.0;
    o[0].variance_lat_m2 = 0.25;
    o[1].s_m = 24.0;
    o[1].d_m = -2.0;
    o[1].variance_lon_m2 = 1.0;
    o[1].variance_lat_m2 = 0.5;
  }
};

TEST(CollisionCost, JetDerivativesMatchCentralDifferences) {
  const TwoObjects objects;
  const auto f = [&]<typename T>(const T* in, T* out) {
    out[0] = collision_cost(in[0], in[1], objects.o, 2, 5.0);
  };
  for (const auto& x : {std::array{18.0, 0.0}, std::array{22.0, -1.0}, std::array{25.5, 1.2}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, x));
  }
}

TEST(CollisionCost, NestedJetSecondDerivativesMatchFiniteDifferences) {
  const TwoObjects objects;
  const auto f = [&]<typename T>(const T* in, T* out) {
    out[0] = collision_cost(in[0], in[1], objects.o, 2, 5.0);
  };
  for (const auto& x : {std::array{18.0, 0.0}, std::array{22.0, -1.0}, std::array{25.5, 1.2}}) {
    EXPECT_TRUE(NestedJetMatchesFiniteDifferences<1>(f, x));
  }
}

}  // namespace
}  // namespace dtmpc
