// Projection of a bivariate Gaussian onto a direction (eq:projection).

#include "dtmpc/uncertainty/projection.h"

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

// Covariance with principal standard deviations (s1, s2) whose first axis
// points along `theta`: R(theta) diag(s1^2, s2^2) R(theta)^T.
Eigen::Matrix2d rotated_covariance(double s1, double s2, double theta) {
  Eigen::Matrix2d r;
  r << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  return r * Eigen::Vector2d(s1 * s1, s2 * s2).asDiagonal() * r.transpose();
}

TEST(ProjectedVariance, MatchesRotatedCovarianceClosedForm) {
  // For u = (cos phi, sin phi): u Sigma u^T = s1^2 cos^2(phi - theta) + s2^2 sin^2(phi - theta).
  const double s1 = 2.0, s2 = 0.5;
  for (double theta = -3.0; theta <= 3.0; theta += 0.37) {
    const Eigen::Matrix2d sigma = rotated_covariance(s1, s2, theta);
    for (double phi = -3.1; phi <= 3.1; phi += 0.29) {
      const double c = std::cos(phi - theta), s = std::sin(phi - theta);
      EXPECT_NEAR(projected_variance(std::cos(phi), std::sin(phi), sigma),
                  s1 * s1 * c * c + s2 * s2 * s * s, 1e-13)
          << "theta " << theta << " phi " << phi;
    }
  }
}

TEST(ProjectedVariance, PrincipalAxesGiveEigenvalues) {
  const double theta = 0.7;
  const Eigen::Matrix2d sigma = rotated_covariance(3.0, 0.4, theta);
  EXPECT_NEAR(projected_variance(std::cos(theta), std::sin(theta), sigma), 9.0, 1e-13);
  EXPECT_NEAR(projected_variance(-std::sin(theta), std::cos(theta), sigma), 0.16, 1e-13);
  // Opposite direction, same variance.
  EXPECT_NEAR(projected_variance(-std::cos(theta), -std::sin(theta), sigma), 9.0, 1e-13);
}

TEST(ProjectedVariance, EqualsQuadraticFormForNonSymmetricLookingInput) {
  Eigen::Matrix2d sigma;
  sigma << 1.5, -0.4, -0.4, 0.7;
  const Eigen::Vector2d u = Eigen::Vector2d(0.6, -0.8);
  EXPECT_NEAR(projected_variance(u.x(), u.y(), sigma), u.dot(sigma * u), 1e-15);
}

TEST(ProjectedVariance, JetDerivativesMatchCentralDifferencesAndHeadingClosedForm) {
  const Eigen::Matrix2d sigma = rotated_covariance(2.0, 0.5, 0.3);
  const auto f = [&]<typename T>(const T* in, T* out) {
    out[0] = projected_variance(in[0], in[1], sigma);
  };
  EXPECT_TRUE(test::JetMatchesCentralDifferences<1>(f, std::array{0.6, -0.8}));
  EXPECT_TRUE(test::JetMatchesCentralDifferences<1>(f, std::array{1.0, 0.0}));
  // A heading as the decision variable: d/dphi = (s2^2 - s1^2) sin(2 (phi - theta)).
  const auto by_heading = [&]<typename T>(const T* in, T* out) {
    using std::cos;
    using std::sin;
    out[0] = projected_variance(cos(in[0]), sin(in[0]), sigma);
  };
  for (double phi : {-2.0, 0.1, 0.3, 1.4}) {
    EXPECT_TRUE(test::JetMatchesCentralDifferences<1>(by_heading, std::array{phi}));
    const auto jac = test::jet_jacobian<1>(by_heading, std::array{phi});
    EXPECT_NEAR(jac[0][0], (0.25 - 4.0) * std::sin(2.0 * (phi - 0.3)), 1e-13);
  }
}

}  // namespace
}  // namespace dtmpc
