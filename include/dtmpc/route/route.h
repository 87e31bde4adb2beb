#pragma once
// A route centerline: a polyline with arc length, smoothed by a C^2 cubic
// spline so that the MPCC reference point, heading and curvature are smooth
// functions of s (paper Section III and Section V-D).
//
// Parameterization: the spline interpolates the polyline vertices at their
// cumulative chord lengths s_i, so s is the polyline arc length at every
// vertex. On a curve of radius R with vertex spacing h the spline's own arc
// length exceeds s by h^2 / (24 R^2) relative (|p'(s)| = 1 + h^2 / (24 R^2)):
// 1e-4 for h = 1 m, R = 20 m; 1e-5 needs R >= 65 m at h = 1 m. Outside
// [0, length()] the route continues as a straight line along the end tangents
// (natural end conditions make this C^2), so s is defined on the whole real
// line.
//
// Frenet convention: d > 0 to the left of the direction of travel; the unit
// normal is n = (-t_y, t_x) for the unit tangent t.

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/core/scalar.h"

namespace dtmpc {

/// A point on the route: position, unit tangent (cos psi_ref, sin psi_ref).
template <typename T>
struct RoutePoint {
  T x;
  T y;
  T cos_heading;
  T sin_heading;
};

/// Frenet coordinates (s along the route, d lateral, left positive) [m].
struct FrenetPoint {
  double s = 0.0;
  double d = 0.0;
};

class Route {
 public:
  /// Builds a route through `vertices` (at least two, all finite, consecutive
  /// vertices at least 1e-6 m apart). Throws std::invalid_argument otherwise.
  explicit Route(std::vector<Eigen::Vector2d> vertices);
  Route() = default;

  double length() const { return knots_.empty() ? 0.0 : knots_.back(); }
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  bool empty() const { return vertices_.empty(); }

  /// Position and first two derivatives of the spline with respect to s at s.
  template <typename T>
  void evaluate(const T& s, T p[2], T dp[2], T ddp[2]) const;

  /// The MPCC reference point (x_ref(s), y_ref(s), psi_ref(s)) of Section V-D,
  /// with psi_ref given by its cosine and sine (the unit tangent).
  ///
  /// For Jet types the four components are differentiated once along s (a
  /// 1-D nested Jet) and lifted by lift_second_order(), which is exact for
  /// first and second derivatives and much cheaper than evaluating the spline
  /// in the caller's K-dimensional Jet.
  template <typename T>
  RoutePoint<T> reference_point(const T& s) const {
    if constexpr (std::is_same_v<T, double>) {
      return reference_point_direct(s);
    } else {
      using J1 = ceres::Jet<double, 1>;
      using J2 = ceres::Jet<J1, 1>;
      J2 t(J1(value_of(s), 0));
      t.v[0] = J1(1.0);
      const RoutePoint<J2> r = reference_point_direct(t);
      auto lift = [&](const J2& g) { return lift_second_order(s, g.a.a, g.a.v[0], g.v[0].v[0]); };
      return {lift(r.x), lift(r.y), lift(r.cos_heading), lift(r.sin_heading)};
    }
  }

  /// reference_point() evaluated directly in T (no lifting).
  template <typename T>
  RoutePoint<T> reference_point_direct(const T& s) const {
    using std::sqrt;
    T p[2], dp[2], ddp[2];
    evaluate(s, p, dp, ddp);
    const T norm = sqrt(dp[0] * dp[0] + dp[1] * dp[1]);
    return {p[0], p[1], dp[0] / norm, dp[1] / norm};
  }

  /// Heading psi_ref(s) [rad] of the tangent.
  template <typename T>
  T heading(const T& s) const {
    using std::atan2;
    T p[2], dp[2], ddp[2];
    evaluate(s, p, dp, ddp);
    return atan2(dp[1], dp[0]);
  }

  /// Signed curvature kappa(s) = (x' y'' - y' x'') / |p'|^3 [1/m], left positive.
  template <typename T>
  T curvature(const T& s) const {
    using std::pow;
    T p[2], dp[2], ddp[2];
    evaluate(s, p, dp, ddp);
    const T n2 = dp[0] * dp[0] + dp[1] * dp[1];
    return (dp[0] * ddp[1] - dp[1] * ddp[0]) / pow(n2, 1.5);
  }

  /// eq:frenet2cartesian — (x, y) = p(s) + d n(s).
  template <typename T>
  Eigen::Matrix<T, 2, 1> frenet_to_cartesian(const T& s, const T& d) const {
    const RoutePoint<T> r = reference_point(s);
    return {r.x - d * r.sin_heading, r.y + d * r.cos_heading};
  }

  /// eq:cartesian2frenet — (s, d) of the point (x, y): the foot of the
  /// perpendicular on the spline, found by Newton's method from the closest
  /// polyline segment. The transformation is not bijective on curved or
  /// self-approaching routes, so with `s_hint` only segments within
  /// `window_m` of the hint are searched, which selects the branch the caller
  /// is on (e.g. the previous projection of the same vehicle).
  FrenetPoint cartesian_to_frenet(double x, double y, std::optional<double> s_hint = std::nullopt,
                                  double window_m = 20.0) const;

  /// Index i of the spline piece [knots_[i], knots_[i+1]] holding s (clamped).
  int piece_index(double s) const;

 private:
  struct Cubic {  // c0 + c1 t + c2 t^2 + c3 t^3, t = s - knot
    double c[4];
  };
  static std::vector<Cubic> natural_spline(const std::vector<double>& knots,
                                           const std::vector<double>& values);

  std::vector<Eigen::Vector2d> vertices_;
  std::vector<double> knots_;  // cumulative chord length at each vertex
  std::vector<Cubic> px_, py_;
};

template <typename T>
void Route::evaluate(const T& s, T p[2], T dp[2], T ddp[2]) const {
  if (knots_.empty()) throw std::logic_error("Route::evaluate on an empty route");
  const double sv = value_of(s);
  const std::vector<Cubic>* pieces[2] = {&px_, &py_};
  if (sv < 0.0 || sv > length()) {
    // Straight continuation along the end tangent.
    const bool before = sv < 0.0;
    const int i = before ? 0 : static_cast<int>(px_.size()) - 1;
    const double h = before ? 0.0 : knots_[i + 1] - knots_[i];
    const double s_end = before ? 0.0 : length();
    for (int k = 0; k < 2; ++k) {
      const double* c = (*pieces[k])[i].c;
      const double v = c[0] + h * (c[1] + h * (c[2] + h * c[3]));
      const double d1 = c[1] + h * (2.0 * c[2] + 3.0 * h * c[3]);
      p[k] = v + d1 * (s - s_end);
      dp[k] = constant<T>(d1);
      ddp[k] = constant<T>(0.0);
    }
    return;
  }
  const int i = piece_index(sv);
  const T t = s - knots_[i];
  for (int k = 0; k < 2; ++k) {
    const double* c = (*pieces[k])[i].c;
    p[k] = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
    dp[k] = c[1] + t * (2.0 * c[2] + 3.0 * c[3] * t);
    ddp[k] = 2.0 * c[2] + 6.0 * c[3] * t;
  }
}

/// Builds route vertices from straight and circular-arc primitives, with a
/// vertex every `spacing_m` metres along each primitive.
class RouteBuilder {
 public:
  RouteBuilder(double x_m, double y_m, double heading_rad, double spacing_m = 1.0);
  /// A straight segment of `length_m` > 0.
  RouteBuilder& straight(double length_m);
  /// A circular arc of `radius_m` > 0 turning by `angle_rad` (left positive).
  RouteBuilder& arc(double radius_m, double angle_rad);
  std::vector<Eigen::Vector2d> vertices() const { return points_; }
  Route build() const { return Route(points_); }

 private:
  std::vector<Eigen::Vector2d> points_;
  double heading_;
  double spacing_;
};

}  // namespace dtmpc
