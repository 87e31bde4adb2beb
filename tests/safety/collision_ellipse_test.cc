// Circle-to-ellipse collision constraint (eq:collision_ellipse) and the ego
// circle cover (dtmpc/safety/collision_ellipse.h).

#include "dtmpc/safety/collision_ellipse.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;

EllipseObstacle make_ellipse(double x, double y, double heading, double a, double b) {
  EllipseObstacle e;
  e.x_m = x;
  e.y_m = y;
  e.heading_rad = heading;
  e.semi_major_m = a;
  e.semi_minor_m = b;
  return e;
}

constexpr double kR = 1.0;     // circle radius [m]
constexpr double kEps = 0.25;  // enlargement [m]

TEST(CollisionEllipseDistance, IsOneExactlyOnTheEnlargedAxesAndAboveOneOutside) {
  const EllipseObstacle e = make_ellipse(3.0, -2.0, 0.0, 4.0, 1.5);
  const double A = 4.0 + kR + kEps;  // enlarged semi-axes
  const double B = 1.5 + kR + kEps;
  for (double sign : {-1.0, 1.0}) {
    // Along the major axis.
    EXPECT_NEAR(collision_ellipse_distance(3.0 + sign * A, -2.0, kR, e, kEps), 1.0, 1e-12);
    EXPECT_GT(collision_ellipse_distance(3.0 + sign * A * (1.0 + 1e-9), -2.0, kR, e, kEps), 1.0);
    EXPECT_LT(collision_ellipse_distance(3.0 + sign * A * (1.0 - 1e-9), -2.0, kR, e, kEps), 1.0);
    // Along the minor axis.
    EXPECT_NEAR(collision_ellipse_distance(3.0, -2.0 + sign * B, kR, e, kEps), 1.0, 1e-12);
    EXPECT_GT(collision_ellipse_distance(3.0, -2.0 + sign * B * (1.0 + 1e-9), kR, e, kEps), 1.0);
    EXPECT_LT(collision_ellipse_distance(3.0, -2.0 + sign * B * (1.0 - 1e-9), kR, e, kEps), 1.0);
  }
  // The printed formula at a generic point.
  const double x = 5.0, y = 0.5;
  EXPECT_NEAR(collision_ellipse_distance(x, y, kR, e, kEps),
              std::sqrt(std::pow((x - 3.0) / A, 2) + std::pow((y + 2.0) / B, 2)), 1e-12);
  // At the centre the 1e-12 floor gives sqrt(1e-12).
  EXPECT_NEAR(collision_ellipse_distance(3.0, -2.0, kR, e, kEps), 1e-6, 1e-15);
}

TEST(CollisionEllipseDistance, RotatesWithTheEllipseHeading) {
  const double h = M_PI / 3.0;
  const EllipseObstacle e = make_ellipse(-1.0, 4.0, h, 3.0, 1.0);
  const double A = 3.0 + kR + kEps, B = 1.0 + kR + kEps;
  const double c = std::cos(h), s = std::sin(h);
  EXPECT_NEAR(collision_ellipse_distance(-1.0 + A * c, 4.0 + A * s, kR, e, kEps), 1.0, 1e-12);
  EXPECT_NEAR(collision_ellipse_distance(-1.0 - B * s, 4.0 + B * c, kR, e, kEps), 1.0, 1e-12);
  // The major-axis length along the minor axis is far outside: D = A / B.
  EXPECT_NEAR(collision_ellipse_distance(-1.0 - A * s, 4.0 + A * c, kR, e, kEps), A / B, 1e-12);
  // Rotating point and ellipse together leaves D unchanged.
  const EllipseObstacle e0 = make_ellipse(0.0, 0.0, 0.0, 3.0, 1.0);
  for (double u = -6.0; u <= 6.0; u += 1.3) {
    for (double v = -4.0; v <= 4.0; v += 0.9) {
      EXPECT_NEAR(
          collision_ellipse_distance(-1.0 + c * u - s * v, 4.0 + s * u + c * v, kR, e, kEps),
          collision_ellipse_distance(u, v, kR, e0, kEps), 1e-12);
    }
  }
}

TEST(CollisionEllipseConstraint, IsOneMinusDistance) {
  const EllipseObstacle e = make_ellipse(1.0, 2.0, 0.4, 2.5, 1.2);
  for (double x : {-3.0, 0.0, 1.5, 6.0}) {
    EXPECT_DOUBLE_EQ(collision_ellipse_constraint(x, 0.7, kR, e, kEps),
                     1.0 - collision_ellipse_distance(x, 0.7, kR, e, kEps));
  }
  EXPECT_GT(collision_ellipse_constraint(1.0, 2.0, kR, e, kEps), 0.0);  // violated at the centre
  EXPECT_LT(collision_ellipse_constraint(20.0, 2.0, kR, e, kEps), 0.0);
}

TEST(CircleEllipseClearance, CircleShapedEllipseGivesCentreDistanceMinusRadii) {
  const EllipseObstacle e = make_ellipse(1.0, 1.0, 0.3, 2.0, 2.0);
  EXPECT_NEAR(circle_ellipse_clearance(6.0, 1.0, 0.5, e), 5.0 - 2.0 - 0.5, 1e-9);
  EXPECT_NEAR(circle_ellipse_clearance(1.0, -3.0, 0.0, e), 2.0, 1e-9);
  EXPECT_NEAR(
      circle_ellipse_clearance(1.0 + 3.0 * std::cos(2.0), 1.0 + 3.0 * std::sin(2.0), 0.25, e), 0.75,
      1e-9);
  // Centre inside: minus the distance to the boundary, minus r.
  EXPECT_NEAR(circle_ellipse_clearance(1.5, 1.0, 0.5, e), -1.5 - 0.5, 1e-9);
  EXPECT_NEAR(circle_ellipse_clearance(1.0, 1.0, 0.0, e), -2.0, 1e-9);
}

TEST(CircleEllipseClearance, PointsOnTheAxesOfAnEllipseMatchClosedForms) {
  const double a = 4.0, b = 1.0, h = 0.8;
  const EllipseObstacle e = make_ellipse(2.0, -1.0, h, a, b);
  // Point at (u, v) in the ellipse frame.
  const auto at = [&](double u, double v, double r) {
    return circle_ellipse_clearance(2.0 + std::cos(h) * u - std::sin(h) * v,
                                    -1.0 + std::sin(h) * u + std::cos(h) * v, r, e);
  };
  // Outside on the major axis: the vertex is nearest.
  EXPECT_NEAR(at(6.0, 0.0, 0.5), 2.0 - 0.5, 1e-9);
  EXPECT_NEAR(at(-7.0, 0.0, 0.0), 3.0, 1e-9);
  // Outside on the minor axis: the co-vertex is nearest.
  EXPECT_NEAR(at(0.0, 3.0, 0.5), 2.0 - 0.5, 1e-9);
  // Inside on the major axis with |u| < (a^2 - b^2) / a: the nearest boundary
  // points are off the axis, at distance b sqrt(1 - u^2 / (a^2 - b^2)).
  for (double u : {0.0, 1.0, -2.5, 3.5}) {
    EXPECT_NEAR(at(u, 0.0, 0.2), -b * std::sqrt(1.0 - u * u / (a * a - b * b)) - 0.2, 1e-9)
        << "u = " << u;
  }
  // Inside beyond the evolute cusp (|u| > 3.75): the vertex is nearest.
  EXPECT_NEAR(at(3.9, 0.0, 0.0), -0.1, 1e-9);
}

TEST(CircleEllipseClearance, IsNegativeExactlyWhenTheCircleOverlapsTheEllipse) {
  const EllipseObstacle e = make_ellipse(0.0, 0.0, 0.0, 3.0, 1.0);
  EXPECT_GT(circle_ellipse_clearance(0.0, 1.6, 0.5, e), 0.0);
  EXPECT_LT(circle_ellipse_clearance(0.0, 1.4, 0.5, e), 0.0);
  EXPECT_LT(circle_ellipse_clearance(0.0, 0.9, 0.0, e), 0.0);
  EXPECT_GT(circle_ellipse_clearance(0.0, 1.1, 0.0, e), 0.0);
}

TEST(EgoCircles, CoveringHasThreeCentresAndTheCornerRadius) {
  const EgoCircles c = EgoCircles::covering(4.5, 1.8);
  EXPECT_DOUBLE_EQ(c.offsets_m[0], -1.5);
  EXPECT_DOUBLE_EQ(c.offsets_m[1], 0.0);
  EXPECT_DOUBLE_EQ(c.offsets_m[2], 1.5);
  EXPECT_DOUBLE_EQ(c.radius_m, std::hypot(0.75, 0.9));
}

TEST(EgoCircles, CoveringCoversTheRectangleCornersAndInterior) {
  for (const auto& [length, width] :
       {std::array{4.5, 1.8}, std::array{3.0, 2.0}, std::array{12.0, 2.5}}) {
    const EgoCircles c = EgoCircles::covering(length, width);
    const auto covered = [&](double px, double py) {
      double best = INFINITY;
      for (double off : c.offsets_m) best = std::min(best, std::hypot(px - off, py));
      return best <= c.radius_m * (1.0 + 1e-12);
    };
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        EXPECT_TRUE(covered(sx * length / 2.0, sy * width / 2.0)) << length << " x " << width;
        // The corners are on the outer circles: the cover is tight.
        EXPECT_NEAR(std::hypot(sx * length / 2.0 - c.offsets_m[sx > 0 ? 2 : 0], sy * width / 2.0),
                    c.radius_m, 1e-12);
      }
    }
    for (int i = 0; i <= 60; ++i) {
      for (int j = 0; j <= 20; ++j) {
        const double px = -length / 2.0 + length * i / 60.0;
        const double py = -width / 2.0 + width * j / 20.0;
        EXPECT_TRUE(covered(px, py)) << "(" << px << ", " << py << ")";
      }
    }
  }
}

TEST(EgoCircleCenter, PlacesCentresAlongTheHeading) {
  const EgoCircles c = EgoCircles::covering(4.5, 1.8);
  const double psi = 0.6;
  for (int k = 0; k < 3; ++k) {
    double cx = 0.0, cy = 0.0;
    ego_circle_center(10.0, -5.0, psi, c, k, &cx, &cy);
    EXPECT_NEAR(cx, 10.0 + c.offsets_m[k] * std::cos(psi), 1e-15);
    EXPECT_NEAR(cy, -5.0 + c.offsets_m[k] * std::sin(psi), 1e-15);
  }
}

TEST(CollisionEllipse, JetDerivativesMatchCentralDifferences) {
  const EllipseObstacle e = make_ellipse(3.0, -2.0, 0.7, 4.0, 1.5);
  const EgoCircles circles = EgoCircles::covering(4.5, 1.8);
  const auto distance = [&]<typename T>(const T* in, T* out) {
    out[0] = collision_ellipse_distance(in[0], in[1], circles.radius_m, e, kEps);
  };
  const auto constraint = [&]<typename T>(const T* in, T* out) {
    out[0] = collision_ellipse_constraint(in[0], in[1], circles.radius_m, e, kEps);
  };
  for (const auto& x : {std::array{0.0, 0.0}, std::array{8.0, 1.0}, std::array{3.5, -2.2},
                        std::array{-4.0, -6.0}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(distance, x));
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(constraint, x));
  }
  // Finite at the centre thanks to the floor under the root (gradient 0 there).
  const auto jac = test::jet_jacobian<1>(distance, std::array{3.0, -2.0});
  EXPECT_TRUE(std::isfinite(jac[0][0]) && std::isfinite(jac[0][1]));
  EXPECT_NEAR(jac[0][0], 0.0, 1e-12);
  for (int k = 0; k < 3; ++k) {
    const auto center = [&]<typename T>(const T* in, T* out) {
      ego_circle_center(in[0], in[1], in[2], circles, k, &out[0], &out[1]);
    };
    // The constraint of circle k as a function of the ego pose.
    const auto pose_constraint = [&]<typename T>(const T* in, T* out) {
      T cx, cy;
      ego_circle_center(in[0], in[1], in[2], circles, k, &cx, &cy);
      out[0] = collision_ellipse_constraint(cx, cy, circles.radius_m, e, kEps);
    };
    for (const auto& x : {std::array{1.0, 2.0, 0.3}, std::array{-5.0, 0.5, -2.0}}) {
      EXPECT_TRUE(JetMatchesCentralDifferences<2>(center, x)) << "k = " << k;
      EXPECT_TRUE(JetMatchesCentralDifferences<1>(pose_constraint, x)) << "k = " << k;
    }
  }
}

TEST(CapsuleEllipseDistance, IsTheSmallestDistanceAlongTheAxisAndAtMostTheCircles) {
  const EgoCircles circles = EgoCircles::covering(4.5, 1.8);
  const EllipseObstacle e = make_ellipse(0.0, 0.0, 0.0, 3.0, 1.5);
  const double sx = 3.0 + circles.radius_m + kEps, sy = 1.5 + circles.radius_m + kEps;
  // Driving past at a constant lateral offset of 2 m, heading along x: while the object is
  // abeam of the axis the capsule's D is the lateral one, 2 / sy, whatever the position.
  for (double x : {-1.4, -0.7, 0.0, 0.3, 1.4}) {
    EXPECT_NEAR(capsule_ellipse_distance(x, 2.0, 0.0, circles, e, kEps), 2.0 / sy, 1e-12) << x;
  }
  // The circles' own D oscillates as they pass: it exceeds the capsule's between them.
  double x_between = 0.5 * circles.offsets_m[2];  // the object midway between two circles
  double circle_min = 1e9;
  for (int c = 0; c < 3; ++c) {
    double cx, cy;
    ego_circle_center(-x_between, 2.0, 0.0, circles, c, &cx, &cy);
    circle_min =
        std::min(circle_min, collision_ellipse_distance(cx, cy, circles.radius_m, e, kEps));
  }
  EXPECT_GT(circle_min, capsule_ellipse_distance(-x_between, 2.0, 0.0, circles, e, kEps) + 1e-3);
  // Beyond the axis' end it is the end's (the front circle's) D.
  const double ahead = -10.0;  // the ego 10 m behind the object, facing it
  const double front = ahead + circles.offsets_m[2];
  EXPECT_NEAR(capsule_ellipse_distance(ahead, 0.0, 0.0, circles, e, kEps), std::abs(front) / sx,
              1e-12);
  // Turned by 90 degrees, the axis runs along y.
  EXPECT_NEAR(capsule_ellipse_distance(4.0, 0.5, M_PI / 2, circles, e, kEps), 4.0 / sx, 1e-12);
}

}  // namespace
}  // namespace dtmpc
