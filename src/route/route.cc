#include "dtmpc/route/route.h"

#include <limits>

namespace dtmpc {

Route::Route(std::vector<Eigen::Vector2d> vertices) : vertices_(std::move(vertices)) {
  if (vertices_.size() < 2) {
    throw std::invalid_argument("Route: needs at least two vertices, got " +
                                std::to_string(vertices_.size()));
  }
  for (size_t i = 0; i < vertices_.size(); ++i) {
    if (!vertices_[i].allFinite()) {
      throw std::invalid_argument("Route: vertex " + std::to_string(i) + " is not finite");
    }
  }
  knots_.resize(vertices_.size());
  knots_[0] = 0.0;
  for (size_t i = 1; i < vertices_.size(); ++i) {
    const double h = (vertices_[i] - vertices_[i - 1]).norm();
    if (!(h > 1e-6)) {
      throw std::invalid_argument("Route: vertices " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " coincide");
    }
    knots_[i] = knots_[i - 1] + h;
  }
  std::vector<double> xs(vertices_.size()), ys(vertices_.size());
  for (size_t i = 0; i < vertices_.size(); ++i) {
    xs[i] = vertices_[i].x();
    ys[i] = vertices_[i].y();
  }
  px_ = natural_spline(knots_, xs);
  py_ = natural_spline(knots_, ys);
}

std::vector<Route::Cubic> Route::natural_spline(const std::vector<double>& s,
                                                const std::vector<double>& y) {
  const int n = static_cast<int>(s.size());
  // Second derivatives m_i with m_0 = m_{n-1} = 0 (natural end conditions),
  // from the tridiagonal system, solved by the Thomas algorithm.
  std::vector<double> m(n, 0.0);
  if (n > 2) {
    std::vector<double> diag(n - 2), upper(n - 2), rhs(n - 2);
    for (int i = 1; i < n - 1; ++i) {
      const double h0 = s[i] - s[i - 1];
      const double h1 = s[i + 1] - s[i];
      diag[i - 1] = 2.0 * (h0 + h1);
      upper[i - 1] = h1;
      rhs[i - 1] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    }
    for (int i = 1; i < n - 2; ++i) {
      const double lower = s[i + 1] - s[i];  // sub-diagonal entry h_i
      const double w = lower / diag[i - 1];
      diag[i] -= w * upper[i - 1];
      rhs[i] -= w * rhs[i - 1];
    }
    for (int i = n - 3; i >= 0; --i) {
      const double next = (i + 1 < n - 2) ? m[i + 2] : 0.0;
      m[i + 1] = (rhs[i] - upper[i] * next) / diag[i];
    }
  }
  std::vector<Cubic> pieces(n - 1);
  for (int i = 0; i < n - 1; ++i) {
    const double h = s[i + 1] - s[i];
    pieces[i].c[0] = y[i];
    pieces[i].c[1] = (y[i + 1] - y[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
    pieces[i].c[2] = m[i] / 2.0;
    pieces[i].c[3] = (m[i + 1] - m[i]) / (6.0 * h);
  }
  return pieces;
}

int Route::piece_index(double s) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
  int i = static_cast<int>(it - knots_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(px_.size()) - 1);
}

FrenetPoint Route::cartesian_to_frenet(double x, double y, std::optional<double> s_hint,
                                       double window_m) const {
  if (knots_.empty()) throw std::logic_error("Route::cartesian_to_frenet on an empty route");
  const Eigen::Vector2d q(x, y);
  int first = 0;
  int last = static_cast<int>(vertices_.size()) - 2;
  if (s_hint) {
    first = piece_index(*s_hint - window_m);
    last = piece_index(*s_hint + window_m);
  }
  // Closest polyline segment gives the initial guess and the Newton bracket.
  double best = std::numeric_limits<double>::infinity();
  double s0 = 0.0;
  for (int i = first; i <= last; ++i) {
    const Eigen::Vector2d a = vertices_[i];
    const Eigen::Vector2d ab = vertices_[i + 1] - a;
    double t = ab.dot(q - a) / ab.squaredNorm();
    // Allow the ends of the route to extend straight.
    if (!(i == 0 && t < 0.0) && !(i == static_cast<int>(vertices_.size()) - 2 && t > 1.0)) {
      t = std::clamp(t, 0.0, 1.0);
    }
    const double dist = (a + t * ab - q).squaredNorm();
    if (dist < best) {
      best = dist;
      s0 = knots_[i] + t * (knots_[i + 1] - knots_[i]);
    }
  }
  // Newton's method on f(s) = (p(s) - q) . p'(s) = 0.
  double s = s0;
  for (int it = 0; it < 30; ++it) {
    double p[2], dp[2], ddp[2];
    evaluate(s, p, dp, ddp);
    const double ex = p[0] - x;
    const double ey = p[1] - y;
    const double f = ex * dp[0] + ey * dp[1];
    const double df = dp[0] * dp[0] + dp[1] * dp[1] + ex * ddp[0] + ey * ddp[1];
    if (!(df > 1e-9)) break;  // not a local minimum of the distance: keep the guess
    const double step = f / df;
    // Stay within two pieces of the polyline guess (the branch selected above).
    s = std::clamp(s - step, s0 - 3.0, s0 + 3.0);
    if (std::abs(step) < 1e-13) break;
  }
  double p[2], dp[2], ddp[2];
  evaluate(s, p, dp, ddp);
  const double norm = std::hypot(dp[0], dp[1]);
  const double d = (-(x - p[0]) * dp[1] + (y - p[1]) * dp[0]) / norm;
  return {s, d};
}

RouteBuilder::RouteBuilder(double x_m, double y_m, double heading_rad, double spacing_m)
    : heading_(heading_rad), spacing_(spacing_m) {
  if (!(spacing_m > 0.0)) throw std::invalid_argument("RouteBuilder: spacing must be > 0");
  points_.emplace_back(x_m, y_m);
}

RouteBuilder& RouteBuilder::straight(double length_m) {
  if (!(length_m > 0.0)) throw std::invalid_argument("RouteBuilder: straight length must be > 0");
  const int n = std::max(1, static_cast<int>(std::ceil(length_m / spacing_ - 1e-9)));
  const Eigen::Vector2d start = points_.back();
  const Eigen::Vector2d dir(std::cos(heading_), std::sin(heading_));
  for (int i = 1; i <= n; ++i) points_.push_back(start + dir * (length_m * i / n));
  return *this;
}

RouteBuilder& RouteBuilder::arc(double radius_m, double angle_rad) {
  if (!(radius_m > 0.0)) throw std::invalid_argument("RouteBuilder: arc radius must be > 0");
  if (angle_rad == 0.0) return *this;
  const double len = radius_m * std::abs(angle_rad);
  const int n = std::max(2, static_cast<int>(std::ceil(len / spacing_ - 1e-9)));
  const double side = angle_rad > 0.0 ? 1.0 : -1.0;  // centre to the left for left turns
  const Eigen::Vector2d start = points_.back();
  const Eigen::Vector2d centre =
      start + side * radius_m * Eigen::Vector2d(-std::sin(heading_), std::cos(heading_));
  const double phi0 = std::atan2(start.y() - centre.y(), start.x() - centre.x());
  for (int i = 1; i <= n; ++i) {
    const double phi = phi0 + angle_rad * i / n;
    points_.push_back(centre + radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  }
  heading_ += angle_rad;
  return *this;
}

}  // namespace dtmpc
