// Route centreline spline, Frenet transformations and validation
// (dtmpc/route/route.h).

#include "dtmpc/route/route.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;

// Straight 20 m east, a 90 degree left arc of radius 20 m, straight 20 m north.
constexpr double kRadius = 20.0;
constexpr double kStraight = 20.0;
constexpr int kArcVertices = 32;  // ceil(R pi / 2) pieces of ~0.98 m
const double kChord = 2.0 * kRadius * std::sin(M_PI / 4.0 / kArcVertices);
const Eigen::Vector2d kCentre(kStraight, kRadius);

Route curved_route() {
  return RouteBuilder(0.0, 0.0, 0.0, 1.0)
      .straight(kStraight)
      .arc(kRadius, M_PI / 2.0)
      .straight(kStraight)
      .build();
}

// s at the start and end of the arc: the knots are cumulative chord lengths.
const double kArcStart = kStraight;
const double kArcEnd = kStraight + kArcVertices * kChord;

TEST(RouteBuilder, PlacesVerticesOnTheStraightsAndTheArc) {
  const std::vector<Eigen::Vector2d> v = RouteBuilder(0.0, 0.0, 0.0, 1.0)
                                             .straight(kStraight)
                                             .arc(kRadius, M_PI / 2.0)
                                             .straight(kStraight)
                                             .vertices();
  ASSERT_EQ(v.size(), 1u + 20u + kArcVertices + 20u);
  for (int i = 0; i <= 20; ++i) EXPECT_NEAR((v[i] - Eigen::Vector2d(i, 0.0)).norm(), 0.0, 1e-12);
  for (int i = 20; i <= 20 + kArcVertices; ++i) {
    EXPECT_NEAR((v[i] - kCentre).norm(), kRadius, 1e-12) << "vertex " << i;
  }
  EXPECT_NEAR((v.back() - Eigen::Vector2d(40.0, 40.0)).norm(), 0.0, 1e-12);
}

TEST(Route, LengthIsTheSumOfChords) {
  const Route route = curved_route();
  EXPECT_NEAR(route.length(), 2.0 * kStraight + kArcVertices * kChord, 1e-12);
  EXPECT_EQ(route.vertices().size(), 73u);
  EXPECT_FALSE(route.empty());
  EXPECT_TRUE(Route().empty());
  EXPECT_EQ(Route().length(), 0.0);
}

TEST(Route, InterpolatesTheVerticesAtTheirKnots) {
  const Route route = curved_route();
  double s = 0.0;
  for (size_t i = 0; i < route.vertices().size(); ++i) {
    if (i > 0) s += (route.vertices()[i] - route.vertices()[i - 1]).norm();
    const RoutePoint<double> p = route.reference_point(s);
    EXPECT_NEAR(p.x, route.vertices()[i].x(), 1e-11) << "vertex " << i;
    EXPECT_NEAR(p.y, route.vertices()[i].y(), 1e-11) << "vertex " << i;
    EXPECT_NEAR(std::hypot(p.cos_heading, p.sin_heading), 1.0, 1e-15);
  }
}

TEST(Route, StraightRouteHasConstantHeadingAndZeroCurvature) {
  const Route route(
      {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(4.0, 5.0), Eigen::Vector2d(7.0, 9.0)});
  for (double s : {0.0, 1.3, 5.0, 9.9, 10.0}) {
    EXPECT_NEAR(route.heading(s), std::atan2(4.0, 3.0), 1e-14);
    EXPECT_NEAR(route.curvature(s), 0.0, 1e-14);
    const Eigen::Vector2d p = route.frenet_to_cartesian(s, 2.0);
    EXPECT_NEAR(p.x(), 1.0 + 0.6 * s - 0.8 * 2.0, 1e-13);  // d = 2 to the left
    EXPECT_NEAR(p.y(), 1.0 + 0.8 * s + 0.6 * 2.0, 1e-13);
  }
}

// Tolerances on the arc, at least 10 m (10 knots) from either junction: the
// natural spline's response to the curvature jump at a junction decays by
// 2 - sqrt(3) ~ 0.27 per knot (~2e-6 of the jump after 10 knots), so the
// interior error bounds of cubic spline interpolation (Hall and Meyer 1976)
// apply with |f''''| = 1/R^3 and h = 0.98 m:
//   position    5/384 h^4 / R^3 ~ 1.5e-6 m,
//   tangent     1/24 h^3 / R^3  ~ 4.9e-6 rad,
//   curvature   3/8 h^2 / R^3   ~ 4.5e-5 1/m  (9e-4 of 1/R).
TEST(Route, ArcInteriorMatchesTheCircleWithinSplineInterpolationBounds) {
  const Route route = curved_route();
  const double h = kChord;
  const double r3 = kRadius * kRadius * kRadius;
  for (double s = kArcStart + 10.0; s <= kArcEnd - 10.0; s += 0.05) {
    const RoutePoint<double> p = route.reference_point(s);
    const Eigen::Vector2d radial = Eigen::Vector2d(p.x, p.y) - kCentre;
    EXPECT_NEAR(radial.norm(), kRadius, 5.0 / 384.0 * std::pow(h, 4) / r3) << "s = " << s;
    // Tangent of the circle at the foot point: the radial direction turned left.
    const double tangent = std::atan2(radial.y(), radial.x()) + M_PI / 2.0;
    EXPECT_NEAR(std::remainder(route.heading(s) - tangent, 2.0 * M_PI), 0.0,
                std::pow(h, 3) / 24.0 / r3)
        << "s = " << s;
    EXPECT_NEAR(route.curvature(s), 1.0 / kRadius, 3.0 / 8.0 * h * h / r3) << "s = " << s;
  }
  // On the straights far from the arc the heading is 0 and pi/2.
  EXPECT_NEAR(route.heading(5.0), 0.0, 1e-4);
  EXPECT_NEAR(route.heading(route.length() - 5.0), M_PI / 2.0, 1e-4);
  EXPECT_NEAR(route.curvature(5.0), 0.0, 1e-3 / kRadius);
}

TEST(Route, SplineSpeedDiffersFromOneByTheChordToArcRatio) {
  // s is the chord length, the spline follows the arc: |p'(s)| = arc / chord
  // = 1 + h^2 / (24 R^2) + O(h^4) on the arc interior, exactly 1 on straights.
  const Route route = curved_route();
  const double expected = (kRadius * M_PI / 2.0 / kArcVertices) / kChord - 1.0;  // 1.0e-4
  for (double s = kArcStart + 10.0; s <= kArcEnd - 10.0; s += 0.1) {
    double p[2], dp[2], ddp[2];
    route.evaluate(s, p, dp, ddp);
    EXPECT_NEAR(std::hypot(dp[0], dp[1]) - 1.0, expected, 0.02 * expected) << "s = " << s;
  }
  const Route straight(
      {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(3.0, 0.0)});
  double p[2], dp[2], ddp[2];
  straight.evaluate(2.2, p, dp, ddp);
  EXPECT_NEAR(std::hypot(dp[0], dp[1]), 1.0, 1e-14);
}

TEST(Route, ExtendsStraightAlongTheEndTangents) {
  const Route route = curved_route();
  const RoutePoint<double> start = route.reference_point(0.0);
  const RoutePoint<double> before = route.reference_point(-5.0);
  EXPECT_NEAR(before.x, start.x - 5.0 * start.cos_heading, 1e-12);
  EXPECT_NEAR(before.y, start.y - 5.0 * start.sin_heading, 1e-12);
  EXPECT_EQ(route.curvature(-5.0), 0.0);
  const RoutePoint<double> end = route.reference_point(route.length());
  const RoutePoint<double> after = route.reference_point(route.length() + 7.0);
  EXPECT_NEAR(after.x, end.x + 7.0 * end.cos_heading, 1e-12);
  EXPECT_NEAR(after.y, end.y + 7.0 * end.sin_heading, 1e-12);
  EXPECT_NEAR(route.heading(route.length() + 7.0), route.heading(route.length()), 1e-15);
}

TEST(Route, FrenetRoundTripRecoversSAndD) {
  const Route route = curved_route();
  int count = 0;
  for (double s = 0.25; s < route.length() - 0.25; s += 0.37) {
    for (double d : {-4.0, -1.7, -0.2, 0.0, 0.6, 2.5, 4.0}) {  // |d| <= R / 5
      const Eigen::Vector2d q = route.frenet_to_cartesian(s, d);
      const FrenetPoint f = route.cartesian_to_frenet(q.x(), q.y());
      EXPECT_NEAR(f.s, s, 1e-9) << "s = " << s << " d = " << d;
      EXPECT_NEAR(f.d, d, 1e-9) << "s = " << s << " d = " << d;
      // With a hint at the true s the same branch is found.
      const FrenetPoint g = route.cartesian_to_frenet(q.x(), q.y(), s + 3.0);
      EXPECT_NEAR(g.s, s, 1e-9);
      EXPECT_NEAR(g.d, d, 1e-9);
      ++count;
    }
  }
  EXPECT_GT(count, 1000);
}

TEST(Route, FrenetRoundTripBeyondTheEnds) {
  const Route route = curved_route();
  for (double s : {-6.0, -0.5, route.length() + 0.5, route.length() + 8.0}) {
    for (double d : {-2.0, 0.0, 3.0}) {
      const Eigen::Vector2d q = route.frenet_to_cartesian(s, d);
      const FrenetPoint f = route.cartesian_to_frenet(q.x(), q.y());
      EXPECT_NEAR(f.s, s, 1e-9) << "s = " << s << " d = " << d;
      EXPECT_NEAR(f.d, d, 1e-9) << "s = " << s << " d = " << d;
    }
  }
  // On the first straight, before the start: s = x, d = y.
  const FrenetPoint f = route.cartesian_to_frenet(-3.0, 1.5);
  EXPECT_NEAR(f.s, -3.0, 1e-9);
  EXPECT_NEAR(f.d, 1.5, 1e-9);
}

TEST(Route, SHintSelectsTheBranchOfAUTurn) {
  // East 30 m, a U-turn of radius 5 m, west 30 m: the branches are at y = 0
  // and y = 10. The point (15, 4) is 4 m left of the first branch (s = 15)
  // and 6 m left of the second (heading west, left is south).
  const Route route =
      RouteBuilder(0.0, 0.0, 0.0, 1.0).straight(30.0).arc(5.0, M_PI).straight(30.0).build();
  const double arc_len = [] {
    const int n = static_cast<int>(std::ceil(5.0 * M_PI - 1e-9));
    return n * 2.0 * 5.0 * std::sin(M_PI / (2.0 * n));
  }();
  const double s_second = 30.0 + arc_len + 15.0;
  const FrenetPoint nearest = route.cartesian_to_frenet(15.0, 4.0);
  EXPECT_NEAR(nearest.s, 15.0, 1e-9);
  EXPECT_NEAR(nearest.d, 4.0, 1e-9);
  const FrenetPoint first = route.cartesian_to_frenet(15.0, 4.0, 14.0);
  EXPECT_NEAR(first.s, 15.0, 1e-9);
  EXPECT_NEAR(first.d, 4.0, 1e-9);
  const FrenetPoint second = route.cartesian_to_frenet(15.0, 4.0, s_second + 1.0);
  EXPECT_NEAR(second.s, s_second, 1e-9);
  EXPECT_NEAR(second.d, 6.0, 1e-9);
  // Both are exact preimages of the point.
  for (const FrenetPoint& f : {first, second}) {
    const Eigen::Vector2d q = route.frenet_to_cartesian(f.s, f.d);
    EXPECT_NEAR(q.x(), 15.0, 1e-9);
    EXPECT_NEAR(q.y(), 4.0, 1e-9);
  }
}

TEST(Route, PieceIndexClampsToTheSplinePieces) {
  const Route route(
      {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(3.0, 0.0)});
  EXPECT_EQ(route.piece_index(-1.0), 0);
  EXPECT_EQ(route.piece_index(0.5), 0);
  EXPECT_EQ(route.piece_index(1.0), 1);
  EXPECT_EQ(route.piece_index(3.0), 1);
  EXPECT_EQ(route.piece_index(10.0), 1);
}

TEST(Route, RejectsFewerThanTwoVertices) {
  EXPECT_THROW(Route(std::vector<Eigen::Vector2d>{}), std::invalid_argument);
  EXPECT_THROW(Route({Eigen::Vector2d(1.0, 2.0)}), std::invalid_argument);
}

TEST(Route, RejectsDuplicateConsecutiveVertices) {
  EXPECT_THROW(Route({Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0)}),
               std::invalid_argument);
  EXPECT_THROW(
      Route({Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 5e-7)}),
      std::invalid_argument);
  // Non-consecutive repeats (a closed loop) are fine.
  EXPECT_NO_THROW(
      Route({Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 0.0)}));
}

TEST(Route, RejectsNonFiniteVerticesAtAnyIndex) {
  const double kInf = std::numeric_limits<double>::infinity();
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector2d& bad :
       {Eigen::Vector2d(kNaN, 0.0), Eigen::Vector2d(0.0, kInf), Eigen::Vector2d(-kInf, 1.0)}) {
    for (int index = 0; index < 3; ++index) {
      std::vector<Eigen::Vector2d> v = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0),
                                        Eigen::Vector2d(2.0, 0.0)};
      v[index] = bad;
      try {
        const Route route(v);
        ADD_FAILURE() << "no exception for vertex " << index << " = " << bad.transpose();
      } catch (const std::invalid_argument& e) {
        // The message names the offending vertex (not a misleading "coincide").
        EXPECT_NE(std::string(e.what()).find("vertex " + std::to_string(index) + " is not finite"),
                  std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(RouteBuilder, RejectsNonPositiveSizes) {
  EXPECT_THROW(RouteBuilder(0.0, 0.0, 0.0, 0.0), std::invalid_argument);
  RouteBuilder b(0.0, 0.0, 0.0);
  EXPECT_THROW(b.straight(0.0), std::invalid_argument);
  EXPECT_THROW(b.arc(-1.0, 0.5), std::invalid_argument);
}

TEST(Route, EmptyRouteThrowsLogicError) {
  const Route empty;
  double p[2], dp[2], ddp[2];
  EXPECT_THROW(empty.evaluate(0.0, p, dp, ddp), std::logic_error);
  EXPECT_THROW(empty.cartesian_to_frenet(0.0, 0.0), std::logic_error);
}

// s inside spline pieces (away from knots, where the third derivative jumps),
// on the first straight, the arc, the last straight, and beyond both ends.
std::vector<double> derivative_sample_s() {
  return {-3.0,          4.5,  19.3, kArcStart + 0.5 * kChord, kArcStart + 10.4 * kChord,
          kArcEnd + 0.5, 65.5, 75.0};
}

TEST(Route, ReferencePointHeadingCurvatureJetDerivativesMatchCentralDifferences) {
  const Route route = curved_route();
  const auto reference = [&]<typename T>(const T* in, T* out) {
    const RoutePoint<T> r = route.reference_point(in[0]);
    out[0] = r.x;
    out[1] = r.y;
    out[2] = r.cos_heading;
    out[3] = r.sin_heading;
  };
  const auto heading = [&]<typename T>(const T* in, T* out) { out[0] = route.heading(in[0]); };
  const auto curvature = [&]<typename T>(const T* in, T* out) { out[0] = route.curvature(in[0]); };
  for (double s : derivative_sample_s()) {
    EXPECT_TRUE(JetMatchesCentralDifferences<4>(reference, std::array{s})) << "s = " << s;
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(heading, std::array{s})) << "s = " << s;
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(curvature, std::array{s})) << "s = " << s;
  }
  // On the arc d psi / ds = kappa |p'|.
  using J = ceres::Jet<double, 1>;
  const double s = kArcStart + 15.5 * kChord;
  double p[2], dp[2], ddp[2];
  route.evaluate(s, p, dp, ddp);
  EXPECT_NEAR(route.heading(J(s, 0)).v[0], route.curvature(s) * std::hypot(dp[0], dp[1]), 1e-14);
}

TEST(Route, EvaluateReturnsConsistentDerivativesAndTheirJets) {
  // dp is the Jet derivative of p and ddp that of dp, inside pieces and on
  // the straight continuations.
  const Route route = curved_route();
  using J = ceres::Jet<double, 1>;
  for (double s : derivative_sample_s()) {
    J p[2], dp[2], ddp[2];
    route.evaluate(J(s, 0), p, dp, ddp);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(p[k].v[0], dp[k].a, 1e-14) << "s = " << s;
      EXPECT_NEAR(dp[k].v[0], ddp[k].a, 1e-14) << "s = " << s;
    }
  }
  const auto f = [&]<typename T>(const T* in, T* out) {
    route.evaluate(in[0], out, out + 2, out + 4);
  };
  for (double s : derivative_sample_s()) {
    EXPECT_TRUE(JetMatchesCentralDifferences<6>(f, std::array{s})) << "s = " << s;
  }
}

TEST(Route, LiftedReferencePointSecondDerivativesMatchDirectEvaluationAndFiniteDifferences) {
  // reference_point() lifts a 1-D nested Jet into the caller's Jet; with s a
  // nonlinear function of two variables (s = z0 + 0.3 z0 z1) the chain rule's
  // second-order terms must survive the lifting.
  const Route route = curved_route();
  const auto lifted = [&]<typename T>(const T* in, T* out) {
    const RoutePoint<T> r = route.reference_point(in[0] + 0.3 * in[0] * in[1]);
    out[0] = r.x;
    out[1] = r.y;
    out[2] = r.cos_heading;
    out[3] = r.sin_heading;
  };
  const auto direct = [&]<typename T>(const T* in, T* out) {
    const RoutePoint<T> r = route.reference_point_direct(in[0] + 0.3 * in[0] * in[1]);
    out[0] = r.x;
    out[1] = r.y;
    out[2] = r.cos_heading;
    out[3] = r.sin_heading;
  };
  for (const auto& z : {std::array{4.5, 0.2}, std::array{25.0, 0.3}, std::array{40.0, 0.5}}) {
    EXPECT_TRUE(test::NestedJetMatchesFiniteDifferences<4>(lifted, z));
    test::Matrix<4, 2> j_lifted{}, j_direct{};
    std::array<test::Matrix<2, 2>, 4> h_lifted{}, h_direct{};
    test::nested_jet_derivatives<4>(lifted, z, &j_lifted, &h_lifted);
    test::nested_jet_derivatives<4>(direct, z, &j_direct, &h_direct);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(j_lifted[i][j], j_direct[i][j], 1e-12);
        for (int k = 0; k < 2; ++k) EXPECT_NEAR(h_lifted[i][j][k], h_direct[i][j][k], 1e-12);
      }
    }
  }
}

TEST(Route, FrenetToCartesianJetDerivativesMatchCentralDifferences) {
  const Route route = curved_route();
  const auto f = [&]<typename T>(const T* in, T* out) {
    const Eigen::Matrix<T, 2, 1> q = route.frenet_to_cartesian(in[0], in[1]);
    out[0] = q(0);
    out[1] = q(1);
  };
  for (double s : derivative_sample_s()) {
    for (double d : {-3.0, 0.0, 1.5}) {
      EXPECT_TRUE(JetMatchesCentralDifferences<2>(f, std::array{s, d})) << "s = " << s;
    }
  }
}

}  // namespace
}  // namespace dtmpc
