#pragma once
// Circle-to-ellipse collision constraint (paper eq:collision_ellipse).
//
// The ego body is covered by three circles along its longitudinal axis; every
// scene object occupies an ellipse. Units: m, rad.

#include <array>
#include <cmath>

#include "dtmpc/core/scalar.h"

namespace dtmpc {

/// Occupancy ellipse of a scene object: centre, heading of the semi-major
/// axis and the semi-axes sigma_x,o (along `heading_rad`) and sigma_y,o [m].
struct EllipseObstacle {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double semi_major_m = 1.0;  ///< sigma_x,o
  double semi_minor_m = 1.0;  ///< sigma_y,o
};

/// Three circles covering a `length_m` x `width_m` rectangle: centres at
/// -L/3, 0, +L/3 along the body axis, radius sqrt((L/6)^2 + (W/2)^2), so each
/// circle covers one third of the rectangle.
struct EgoCircles {
  std::array<double, 3> offsets_m{};
  double radius_m = 0.0;
  static EgoCircles covering(double length_m, double width_m) {
    EgoCircles c;
    c.offsets_m = {-length_m / 3.0, 0.0, length_m / 3.0};
    c.radius_m = std::hypot(length_m / 6.0, width_m / 2.0);
    return c;
  }
};

/// Centre of ego circle `k` for a body pose (x, y, psi).
template <typename T>
void ego_circle_center(const T& x, const T& y, const T& psi, const EgoCircles& circles, int k,
                       T* cx, T* cy) {
  using std::cos;
  using std::sin;
  *cx = x + circles.offsets_m[k] * cos(psi);
  *cy = y + circles.offsets_m[k] * sin(psi);
}

/// eq:collision_ellipse for one circle (centre (xk, yk), radius r) and one
/// ellipse, in the ellipse's own frame (with heading 0 this is the printed
/// formula):
///   D = sqrt( (dx / (sigma_x,o + r + eps))^2 + (dy / (sigma_y,o + r + eps))^2 ).
/// D > 1 means separated. `eps` [m] enlarges the ellipse towards the
/// Minkowski sum of circle and ellipse. A floor of 1e-12 under the root keeps
/// derivatives finite at the ellipse centre.
template <typename T>
T collision_ellipse_distance(const T& xk, const T& yk, double r, const EllipseObstacle& e,
                             double eps) {
  using std::sqrt;
  const double c = std::cos(e.heading_rad);
  const double s = std::sin(e.heading_rad);
  const T dx = xk - e.x_m;
  const T dy = yk - e.y_m;
  const T along = (c * dx + s * dy) / (e.semi_major_m + r + eps);
  const T across = (-s * dx + c * dy) / (e.semi_minor_m + r + eps);
  return sqrt(along * along + across * across + 1e-12);
}

/// g_crc of eq:collision_ellipse as a constraint g <= 0: g = 1 - D.
template <typename T>
T collision_ellipse_constraint(const T& xk, const T& yk, double r, const EllipseObstacle& e,
                               double eps) {
  return constant<T>(1.0) - collision_ellipse_distance(xk, yk, r, e, eps);
}

/// The normalised distance D of eq:collision_ellipse for the ego's capsule: every circle of
/// radius `circles.radius_m` centred on the body axis between the rear and the front circle
/// (a superset of the three circles), at body pose (x, y, psi). Since D is a norm of a linear
/// map of the circle centre, the capsule's D is the distance from the origin to the mapped
/// axis segment: <= the D of each of the three circles, > 1 when the capsule is outside the
/// enlarged ellipse. Unlike the three circles' D, it does not oscillate as the ego drives past
/// an object at a constant lateral offset (its smallest value is where the object is abeam),
/// so it measures how deep the ego is inside an ellipse (the plan verdict,
/// planner/plan_verdict.h). Not a row of the OCP.
double capsule_ellipse_distance(double x, double y, double psi, const EgoCircles& circles,
                                const EllipseObstacle& e, double eps);

/// Euclidean clearance [m] between a circle (centre (px, py), radius r) and
/// the ellipse boundary: distance from the centre to the ellipse minus r;
/// negative when the circle centre lies inside the ellipse (then minus the
/// distance to the boundary) or the circle overlaps it. For reporting only.
double circle_ellipse_clearance(double px, double py, double r, const EllipseObstacle& e);

}  // namespace dtmpc
