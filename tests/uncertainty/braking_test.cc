// Braking and stop distances, Lemma 1 and Lemma 2 (dtmpc/uncertainty/braking.h).

#include "dtmpc/uncertainty/braking.h"

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;

// Sample variance (unbiased) of `xs`.
double sample_variance(const std::vector<double>& xs) {
  double mean = 0.0;
  for (double x : xs) mean += x;
  mean /= static_cast<double>(xs.size());
  double ss = 0.0;
  for (double x : xs) ss += (x - mean) * (x - mean);
  return ss / static_cast<double>(xs.size() - 1);
}

TEST(BrakingDistance, TenMpsAtEightMps2Is6p25Metres) {
  EXPECT_DOUBLE_EQ(braking_distance(10.0, 8.0), 6.25);
  EXPECT_DOUBLE_EQ(braking_distance(0.0, 8.0), 0.0);
  // Quadratic in v, inverse in a.
  EXPECT_DOUBLE_EQ(braking_distance(20.0, 8.0), 25.0);
  EXPECT_DOUBLE_EQ(braking_distance(10.0, 4.0), 12.5);
}

TEST(StopDistance, IsPositionPlusBrakingDistance) {
  EXPECT_DOUBLE_EQ(stop_distance(3.0, 10.0, 8.0), 9.25);
  EXPECT_DOUBLE_EQ(stop_distance(-2.0, 0.0, 8.0), -2.0);
}

TEST(BrakingDistanceVariance, MatchesLemma1ClosedForm) {
  // (v/a)^2 sigma_v^2 + (v^2 / (2 a^2))^2 sigma_a^2 with v = 10, a = 8,
  // sigma_v = 0.2, sigma_a = 0.5: 1.25^2 * 0.04 + 0.78125^2 * 0.25.
  EXPECT_NEAR(braking_distance_variance(10.0, 8.0, 0.2, 0.5), 0.0625 + 0.152587890625, 1e-15);
  EXPECT_DOUBLE_EQ(braking_distance_variance(10.0, 8.0, 0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(braking_distance_variance(0.0, 8.0, 0.2, 0.5), 0.0);
}

TEST(StopDistanceVariance, AddsPositionVarianceToBrakingVariance) {
  EXPECT_NEAR(stop_distance_variance(10.0, 8.0, 0.3, 0.2, 0.5), 0.09 + 0.0625 + 0.152587890625,
              1e-15);
  // At standstill only the position uncertainty remains.
  EXPECT_DOUBLE_EQ(stop_distance_variance(0.0, 8.0, 0.3, 0.2, 0.5), 0.09);
}

// Monte Carlo setting: small sigmas so that the first-order (Taylor) variance
// is accurate; second-order terms are O(sigma^2 / v^2) ~ 1e-4 relative. The
// sampling error of a variance from n = 2e5 samples is sqrt(2 / n) ~ 0.3 %,
// so the 3 % tolerance is ~10 standard errors.
constexpr double kV = 10.0;
constexpr double kA = 8.0;
constexpr double kSigmaV = 0.05;
constexpr double kSigmaA = 0.05;
constexpr double kSigmaS = 0.1;
constexpr int kSamples = 200000;

TEST(BrakingDistanceVariance, Lemma1AgreesWithMonteCarloWithinThreePercent) {
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> samples(kSamples);
  for (double& x : samples) {
    const double v = kV + kSigmaV * normal(rng);
    const double a = kA + kSigmaA * normal(rng);
    x = braking_distance(v, a);
  }
  const double lemma1 = braking_distance_variance(kV, kA, kSigmaV, kSigmaA);
  const double mc = sample_variance(samples);
  EXPECT_NEAR(mc / lemma1, 1.0, 0.03) << "Monte Carlo " << mc << " vs Lemma 1 " << lemma1;
}

TEST(StopDistanceVariance, Lemma2UsesPositionSigmaAsConfirmedByMonteCarlo) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> samples(kSamples);
  const double s = 12.0;
  for (double& x : samples) {
    const double zeta_s = kSigmaS * normal(rng);
    const double v = kV + kSigmaV * normal(rng);
    const double a = kA + kSigmaA * normal(rng);
    x = s + zeta_s + braking_distance(v, a);
  }
  const double mc = sample_variance(samples);
  const double lemma2 = stop_distance_variance(kV, kA, kSigmaS, kSigmaV, kSigmaA);
  EXPECT_NEAR(mc / lemma2, 1.0, 0.03) << "Monte Carlo " << mc << " vs Lemma 2 " << lemma2;
  // The statement as printed (sigma_v^2 + sigma_brake^2 = 0.0079 m^2) is about
  // half the sampled variance (0.0154 m^2), so the Monte Carlo really
  // distinguishes the two readings.
  const double printed = kSigmaV * kSigmaV + braking_distance_variance(kV, kA, kSigmaV, kSigmaA);
  EXPECT_GT(std::abs(mc / printed - 1.0), 0.3) << "printed statement " << printed;
}

TEST(BrakingDistance, JetDerivativesMatchClosedFormAndCentralDifferences) {
  using J = ceres::Jet<double, 2>;
  const J d = braking_distance(J(10.0, 0), J(8.0, 1));
  EXPECT_DOUBLE_EQ(d.v[0], 10.0 / 8.0);                  // v / a
  EXPECT_DOUBLE_EQ(d.v[1], -100.0 / (2.0 * 8.0 * 8.0));  // -v^2 / (2 a^2)
  const auto f = []<typename T>(const T* in, T* out) { out[0] = braking_distance(in[0], in[1]); };
  for (const auto& x : {std::array{10.0, 8.0}, std::array{0.5, 3.0}, std::array{25.0, 9.5}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, x));
  }
}

TEST(BrakingDistanceVariance, JetDerivativesMatchCentralDifferences) {
  const auto f = []<typename T>(const T* in, T* out) {
    out[0] = braking_distance_variance(in[0], in[1], 0.2, 0.5);
  };
  for (const auto& x : {std::array{10.0, 8.0}, std::array{0.5, 3.0}, std::array{25.0, 9.5}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, x));
  }
}

TEST(StopDistance, JetDerivativesMatchCentralDifferences) {
  const auto f = []<typename T>(const T* in, T* out) {
    out[0] = stop_distance(in[0], in[1], in[2]);
  };
  for (const auto& x : {std::array{0.0, 10.0, 8.0}, std::array{-4.0, 2.0, 6.0}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, x));
  }
}

TEST(StopDistanceVariance, JetDerivativesMatchCentralDifferences) {
  const auto f = []<typename T>(const T* in, T* out) {
    out[0] = stop_distance_variance(in[0], in[1], 0.3, 0.2, 0.5);
  };
  for (const auto& x : {std::array{10.0, 8.0}, std::array{3.0, 5.0}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, x));
  }
}

}  // namespace
}  // namespace dtmpc
