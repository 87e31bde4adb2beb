#include "dtmpc/safety/collision_ellipse.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dtmpc {
namespace {

// Distance from (u, v) to the ellipse (a cos t, b sin t), by dense sampling
// of t followed by golden-section refinement around the best sample.
double point_ellipse_distance(double a, double b, double u, double v) {
  auto dist2 = [&](double t) {
    const double dx = a * std::cos(t) - u;
    const double dy = b * std::sin(t) - v;
    return dx * dx + dy * dy;
  };
  constexpr int kSamples = 256;
  double best_t = 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kSamples; ++i) {
    const double t = 2.0 * M_PI * i / kSamples;
    const double d = dist2(t);
    if (d < best) {
      best = d;
      best_t = t;
    }
  }
  double lo = best_t - 2.0 * M_PI / kSamples;
  double hi = best_t + 2.0 * M_PI / kSamples;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double m1 = hi - g * (hi - lo);
    const double m2 = lo + g * (hi - lo);
    if (dist2(m1) < dist2(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::sqrt(std::min(best, dist2(0.5 * (lo + hi))));
}

}  // namespace

double capsule_ellipse_distance(double x, double y, double psi, const EgoCircles& circles,
                                const EllipseObstacle& e, double eps) {
  const double c = std::cos(e.heading_rad);
  const double s = std::sin(e.heading_rad);
  const double sx = e.semi_major_m + circles.radius_m + eps;
  const double sy = e.semi_minor_m + circles.radius_m + eps;
  // The ends of the axis (rear and front circle centres) in the ellipse's normalised frame.
  auto normalised = [&](double offset, double* u, double* v) {
    const double cx = x + offset * std::cos(psi);
    const double cy = y + offset * std::sin(psi);
    *u = (c * (cx - e.x_m) + s * (cy - e.y_m)) / sx;
    *v = (-s * (cx - e.x_m) + c * (cy - e.y_m)) / sy;
  };
  double u0, v0, u1, v1;
  normalised(circles.offsets_m.front(), &u0, &v0);
  normalised(circles.offsets_m.back(), &u1, &v1);
  const double du = u1 - u0, dv = v1 - v0;
  const double len2 = du * du + dv * dv;
  const double t = len2 > 0.0 ? std::clamp(-(u0 * du + v0 * dv) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(u0 + t * du, v0 + t * dv);
}

double circle_ellipse_clearance(double px, double py, double r, const EllipseObstacle& e) {
  const double c = std::cos(e.heading_rad);
  const double s = std::sin(e.heading_rad);
  const double u = c * (px - e.x_m) + s * (py - e.y_m);
  const double v = -s * (px - e.x_m) + c * (py - e.y_m);
  const double a = e.semi_major_m;
  const double b = e.semi_minor_m;
  const double dist = point_ellipse_distance(a, b, u, v);
  const bool inside = (u * u) / (a * a) + (v * v) / (b * b) < 1.0;
  return (inside ? -dist : dist) - r;
}

}  // namespace dtmpc
