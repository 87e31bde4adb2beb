// MPCC contouring errors (eq:mpcc_error, dtmpc/route/mpcc.h).

#include "dtmpc/route/mpcc.h"

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "dtmpc/route/route.h"

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

Route curved_route() {
  return RouteBuilder(0.0, 0.0, 0.0, 1.0)
      .straight(20.0)
      .arc(20.0, M_PI / 2.0)
      .straight(20.0)
      .build();
}

TEST(MpccErrors, NormalOffsetGivesMinusElonAndTangentOffsetGivesMinusElat) {
  // The paper's naming: e_lon is the offset (p_ref - p) along the normal,
  // e_lat the offset along the tangent (see the doc comment of mpcc_errors).
  const Route route = curved_route();
  for (double s : {5.0, 27.3, 35.0, 48.0, 60.0}) {
    const RoutePoint<double> r = route.reference_point(s);
    const Eigen::Vector2d t(r.cos_heading, r.sin_heading);
    const Eigen::Vector2d n(-r.sin_heading, r.cos_heading);
    for (double d : {-2.0, 0.0, 0.7, 3.0}) {
      for (double l : {-1.5, 0.0, 0.4, 2.0}) {
        const Eigen::Vector2d p = Eigen::Vector2d(r.x, r.y) + d * n + l * t;
        const ContouringErrors<double> e = mpcc_errors(p.x(), p.y(), r);
        EXPECT_NEAR(e.e_lon, -d, 1e-12) << "s " << s << " d " << d << " l " << l;
        EXPECT_NEAR(e.e_lat, -l, 1e-12) << "s " << s << " d " << d << " l " << l;
      }
    }
  }
}

TEST(MpccErrors, MatchesThePrintedFormulaForAHandMadeReference) {
  // psi_ref = 30 degrees at (1, 2); vehicle at (0.5, 3).
  const double psi = M_PI / 6.0;
  const RoutePoint<double> r{1.0, 2.0, std::cos(psi), std::sin(psi)};
  const ContouringErrors<double> e = mpcc_errors(0.5, 3.0, r);
  EXPECT_NEAR(e.e_lon, -(1.0 - 0.5) * std::sin(psi) + (2.0 - 3.0) * std::cos(psi), 1e-15);
  EXPECT_NEAR(e.e_lat, (1.0 - 0.5) * std::cos(psi) + (2.0 - 3.0) * std::sin(psi), 1e-15);
}

TEST(MpccErrors, FrenetPointHasElonMinusDAndNoElat) {
  const Route route = curved_route();
  for (double s : {3.0, 31.0, 55.0}) {
    for (double d : {-2.5, 1.0}) {
      const Eigen::Vector2d p = route.frenet_to_cartesian(s, d);
      const ContouringErrors<double> e = mpcc_errors(p.x(), p.y(), route.reference_point(s));
      EXPECT_NEAR(e.e_lon, -d, 1e-12);
      EXPECT_NEAR(e.e_lat, 0.0, 1e-12);
    }
  }
}

TEST(MpccErrors, JetDerivativesThroughTheRouteMatchCentralDifferences) {
  const Route route = curved_route();
  // z = (x, y, s): the errors as the MPCC cost sees them.
  const auto f = [&]<typename T>(const T* in, T* out) {
    const ContouringErrors<T> e = mpcc_errors(in[0], in[1], route.reference_point(in[2]));
    out[0] = e.e_lon;
    out[1] = e.e_lat;
  };
  for (const auto& z : {std::array{4.0, 0.5, 4.3}, std::array{30.0, 6.0, 31.2},
                        std::array{38.5, 25.0, 45.7}, std::array{41.0, 50.0, 61.5}}) {
    EXPECT_TRUE(test::JetMatchesCentralDifferences<2>(f, z));
  }
}

}  // namespace
}  // namespace dtmpc
