// The standard normal quantile phi^-1 (dtmpc/uncertainty/quantile.h).

#include "dtmpc/uncertainty/quantile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;

// Phi(x) written independently of the implementation under test.
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double normal_pdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI); }

TEST(StandardNormalQuantile, MatchesTabulatedValuesOfTheChanceConstraintLevels) {
  // Four digits as tabulated, then full double precision (reference values
  // from Wichura's AS 241 as implemented by Python's statistics.NormalDist).
  EXPECT_NEAR(standard_normal_quantile(0.95), 1.6449, 5e-5);
  EXPECT_NEAR(standard_normal_quantile(0.99), 2.3263, 5e-5);
  EXPECT_NEAR(standard_normal_quantile(0.95), 1.6448536269514715, 1e-13);
  EXPECT_NEAR(standard_normal_quantile(0.99), 2.3263478740408408, 1e-13);
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.9599639845400536, 1e-13);
  EXPECT_NEAR(standard_normal_quantile(0.3), -0.5244005127080407, 1e-13);
}

TEST(StandardNormalQuantile, MedianIsZero) {
  EXPECT_NEAR(standard_normal_quantile(0.5), 0.0, 1e-15);
}

TEST(StandardNormalQuantile, TailValuesInBothRationalBranches) {
  // p < 0.02425 and p > 1 - 0.02425 use the tail approximation.
  EXPECT_NEAR(standard_normal_quantile(1e-6), -4.753424308822899, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(1e-3), -3.090232306167813, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(0.999), 3.090232306167813, 1e-11);
  EXPECT_NEAR(standard_normal_quantile(1e-10), -6.361340902404056, 1e-11);
}

TEST(StandardNormalQuantile, IsAntisymmetricAboutOneHalf) {
  for (double p : {1e-6, 1e-3, 0.01, 0.02, 0.02425, 0.05, 0.2, 0.4, 0.49}) {
    // 1 - p is not exact in floating point; compare against the exact
    // quantile change caused by that rounding (dx = dp / pdf).
    const double q = 1.0 - p;
    const double rounding = ((1.0 - q) - p) / normal_pdf(standard_normal_quantile(p));
    EXPECT_NEAR(standard_normal_quantile(p), -standard_normal_quantile(q) + rounding,
                1e-12 * (1.0 + std::abs(standard_normal_quantile(p))))
        << "p = " << p;
  }
}

TEST(StandardNormalQuantile, InvertsTheNormalCdfToNearMachinePrecision) {
  for (double p = 0.001; p < 1.0; p += 0.001) {
    EXPECT_NEAR(normal_cdf(standard_normal_quantile(p)), p, 4e-16 + 1e-14 * p) << "p = " << p;
  }
  for (double p : {1e-12, 1e-9, 1e-6, 1e-4, 0.0242, 0.0243}) {
    EXPECT_NEAR(normal_cdf(standard_normal_quantile(p)) / p, 1.0, 1e-13) << "p = " << p;
  }
}

TEST(StandardNormalQuantile, ThrowsOutsideTheOpenUnitInterval) {
  for (double p : {0.0, 1.0, -0.1, 1.5, -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(standard_normal_quantile(p), std::domain_error) << "p = " << p;
  }
  EXPECT_THROW(standard_normal_quantile(ceres::Jet<double, 1>(1.0, 0)), std::domain_error);
  EXPECT_NO_THROW(standard_normal_quantile(std::numeric_limits<double>::denorm_min()));
}

TEST(ChanceQuantile, IsTheUpperQuantileOfTheRisk) {
  EXPECT_NEAR(chance_quantile(0.05), 1.6448536269514715, 1e-12);
  EXPECT_NEAR(chance_quantile(0.01), 2.3263478740408408, 1e-12);
  EXPECT_NEAR(chance_quantile(0.5), 0.0, 1e-15);
  // Small risks: 1 - alpha rounds, costing ~eps / pdf in the quantile.
  EXPECT_NEAR(chance_quantile(1e-6), 4.753424308822899, 1e-10);
  EXPECT_THROW(chance_quantile(0.0), std::domain_error);
  EXPECT_THROW(chance_quantile(1.0), std::domain_error);
}

TEST(StandardNormalQuantile, JetDerivativeIsReciprocalPdf) {
  // d phi^-1 / dp = 1 / pdf(phi^-1(p)); the Jet differentiates the refined
  // approximation, which matches the exact derivative to ~1e-9 relative.
  for (double p : {1e-6, 0.01, 0.1, 0.5, 0.8, 0.95, 0.99, 0.999}) {
    const ceres::Jet<double, 1> x = standard_normal_quantile(ceres::Jet<double, 1>(p, 0));
    EXPECT_NEAR(x.v[0] * normal_pdf(x.a), 1.0, 1e-9) << "p = " << p;
  }
}

TEST(StandardNormalQuantile, JetDerivativeMatchesCentralDifferencesInEveryBranch) {
  const auto f = []<typename T>(const T* in, T* out) { out[0] = standard_normal_quantile(in[0]); };
  const auto g = []<typename T>(const T* in, T* out) { out[0] = chance_quantile(in[0]); };
  // The quantile's higher derivatives grow like 1 / min(p, 1 - p)^k near the
  // ends of (0, 1), so the step is scaled with the distance to the nearer end
  // (which also keeps p +- h inside the domain); the round-off of the
  // difference grows as 1 / h, hence the floor widened by the same factor.
  for (double p : {0.001, 0.01, 0.3, 0.5, 0.9, 0.99, 0.999}) {
    const double scale = std::min(p, 1.0 - p);
    test::FdOptions o;
    o.absolute_step = test::kCbrtEps * scale;
    o.abs_floor = 1e-8 / scale;
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, std::array{p}, o)) << "p = " << p;
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(g, std::array{p}, o)) << "alpha = " << p;
  }
}

}  // namespace
}  // namespace dtmpc
