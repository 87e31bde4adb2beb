// Value, range and asymmetric cost-term templates (dtmpc/costs/cost_templates.h).

#include "dtmpc/costs/cost_templates.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;
using test::NestedJetMatchesFiniteDifferences;

TEST(ValueTerm, IsWeightedSquaredDeviation) {
  EXPECT_DOUBLE_EQ(value_term(3.0, 1.0, 2.0), 8.0);
  EXPECT_DOUBLE_EQ(value_term(-1.5, 0.5, 0.25), 1.0);
  EXPECT_DOUBLE_EQ(value_term(0.5, 0.5, 7.0), 0.0);
}

TEST(RangeTerm, IsZeroInsideAndOnTheBounds) {
  for (double x : {-1.0, -0.999, 0.0, 0.5, 1.999, 2.0}) {
    EXPECT_EQ(range_term(x, -1.0, 2.0, 3.0), 0.0) << "x = " << x;
  }
}

TEST(RangeTerm, IsWeightedSquaredExcessOutside) {
  EXPECT_DOUBLE_EQ(range_term(3.0, -1.0, 2.0, 3.0), 3.0);
  EXPECT_DOUBLE_EQ(range_term(4.5, -1.0, 2.0, 3.0), 3.0 * 6.25);
  EXPECT_DOUBLE_EQ(range_term(-3.0, -1.0, 2.0, 3.0), 12.0);
}

TEST(RangeTerm, IsContinuouslyDifferentiableAtTheBounds) {
  using J = ceres::Jet<double, 1>;
  for (double bound : {-1.0, 2.0}) {
    for (double x : {bound - 1e-9, bound, bound + 1e-9}) {
      const J r = range_term(J(x, 0), -1.0, 2.0, 3.0);
      EXPECT_NEAR(r.a, 0.0, 1e-17);
      EXPECT_NEAR(r.v[0], 0.0, 1e-8) << "x = " << x;  // slope 2 w (x - bound) -> 0
    }
  }
}

TEST(AsymmetricTerm, IsQuadraticAboveAndCauchyBelowTheOptimum) {
  EXPECT_DOUBLE_EQ(asymmetric_term(4.0, 2.0, 3.0), 12.0);
  EXPECT_DOUBLE_EQ(asymmetric_term(0.0, 2.0, 3.0), 3.0 * std::log(5.0));
  EXPECT_DOUBLE_EQ(asymmetric_term(2.0, 2.0, 3.0), 0.0);
  // The Cauchy side grows only logarithmically: tolerant to being slow.
  EXPECT_LT(asymmetric_term(-8.0, 2.0, 3.0), asymmetric_term(12.0, 2.0, 3.0) / 10.0);
}

TEST(AsymmetricTerm, CauchyBranchIsTheTermBelowTheOptimumOnly) {
  const double x_star = 2.0, w = 3.0;
  const CauchyBranch b = asymmetric_term_cauchy_branch(x_star, w);
  EXPECT_EQ(b.split, x_star);
  // 1/2 rho(r^2), rho(s) = loss_scale log(1 + s), r = x - split: the term below x*.
  const auto loss = [&](double x) {
    return 0.5 * b.loss_scale * std::log1p((x - b.split) * (x - b.split));
  };
  for (double x : {-8.0, -1.0, 0.0, 1.5, 1.999}) {
    EXPECT_NEAR(loss(x), asymmetric_term(x, x_star, w), 1e-12) << x;
  }
  // Above x* the term is the quadratic, which the loss is not.
  EXPECT_GT(std::abs(loss(5.0) - asymmetric_term(5.0, x_star, w)), 1.0);
}

TEST(AsymmetricTerm, ValueSlopeAndCurvatureAgreeFromBothSidesOfTheOptimum) {
  // Nested Jets give value, first and second derivative at x* - h, x*, x* + h.
  using J1 = ceres::Jet<double, 1>;
  using J2 = ceres::Jet<J1, 1>;
  const double x_star = 2.0, w = 3.0;
  const auto derivatives = [&](double x) {
    J2 xj(J1(x, 0));
    xj.v[0] = J1(1.0);
    const J2 c = asymmetric_term(xj, x_star, w);
    return std::array{c.a.a, c.a.v[0], c.v[0].v[0]};
  };
  const auto at = derivatives(x_star);
  EXPECT_EQ(at[0], 0.0);
  EXPECT_EQ(at[1], 0.0);
  EXPECT_DOUBLE_EQ(at[2], 2.0 * w);
  for (double h : {1e-4, 1e-6, 1e-8}) {
    const auto below = derivatives(x_star - h);
    const auto above = derivatives(x_star + h);
    // Values differ by w h^4 / 2; log(1 + h^2) rounds to 0 once h^2 < eps.
    EXPECT_NEAR(below[0], above[0], w * (h * h * h * h + 2.3e-16));
    EXPECT_NEAR(below[1], -above[1], 4.0 * w * h * h);  // slopes +-2 w h up to O(h^3)
    EXPECT_NEAR(below[2], above[2], 12.0 * w * h * h);  // curvature 2 w (1 - 3 h^2 + ...)
    EXPECT_NEAR(below[2], 2.0 * w, 12.0 * w * h * h);
  }
  // One-sided finite differences of the slope give the same curvature.
  using J = ceres::Jet<double, 1>;
  const auto slope = [&](double x) { return asymmetric_term(J(x, 0), x_star, w).v[0]; };
  const double h = 1e-6;
  EXPECT_NEAR((slope(x_star) - slope(x_star - h)) / h, 2.0 * w, 1e-8);
  EXPECT_NEAR((slope(x_star + h) - slope(x_star)) / h, 2.0 * w, 1e-8);
}

TEST(CostTemplates, JetDerivativesMatchCentralDifferences) {
  const auto value = []<typename T>(const T* in, T* out) { out[0] = value_term(in[0], 1.5, 2.0); };
  const auto range = []<typename T>(const T* in, T* out) {
    out[0] = range_term(in[0], -1.0, 2.0, 3.0);
  };
  const auto asym = []<typename T>(const T* in, T* out) {
    out[0] = asymmetric_term(in[0], 2.0, 3.0);
  };
  for (double x : {-4.0, -0.3, 1.5, 2.7}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(value, std::array{x}));
  }
  // Away from the kinks at -1 and 2 (the FD stencil must not straddle them).
  for (double x : {-3.0, -1.2, 0.0, 1.0, 2.3, 5.0}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(range, std::array{x})) << "x = " << x;
  }
  // Both sides of x* = 2, and at x* itself (C^2, so the stencil may straddle).
  for (double x : {-5.0, 0.0, 1.9, 2.0, 2.1, 6.0}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(asym, std::array{x})) << "x = " << x;
  }
}

TEST(AsymmetricTerm, NestedJetSecondDerivativeMatchesFiniteDifferencesOnBothSides) {
  const auto asym = []<typename T>(const T* in, T* out) {
    out[0] = asymmetric_term(in[0], 2.0, 3.0);
  };
  for (double x : {-5.0, 0.0, 1.9, 2.1, 6.0}) {
    EXPECT_TRUE(NestedJetMatchesFiniteDifferences<1>(asym, std::array{x})) << "x = " << x;
  }
}

}  // namespace
}  // namespace dtmpc
