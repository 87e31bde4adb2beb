#pragma once
// Geometry in normalised axes coordinates, u = 0..1 left..right and v = 0..1
// bottom..top, and its numeric clipping: geometry is cut to the axes widened
// by kGuard axis lengths on every side, far outside the SVG clip path but
// bounded, so no huge pixel coordinates are written. long double keeps |u|,
// |v| finite for every finite double.

#include <cmath>
#include <vector>

namespace dtmpc::plot::internal {

/// Half-width of the guard box beyond the axes, in axis lengths.
inline constexpr long double kGuard = 4.0L;
inline constexpr long double kGuardLo = -kGuard;
inline constexpr long double kGuardHi = 1.0L + kGuard;

/// Both coordinates finite.
inline bool finite2(double a, double b) { return std::isfinite(a) && std::isfinite(b); }

struct UV {
  long double u = 0.0L;
  long double v = 0.0L;
};

/// Inside the guard box.
inline bool in_guard(const UV& p) {
  return p.u >= kGuardLo && p.u <= kGuardHi && p.v >= kGuardLo && p.v <= kGuardHi;
}

/// Liang-Barsky: clips segment a-b to the guard box; false if nothing is left.
bool clip_segment(UV* a, UV* b);

/// Splits a polyline into the runs that lie inside the guard box.
std::vector<std::vector<UV>> clip_polyline(const std::vector<UV>& run);

/// Sutherland-Hodgman: clips a polygon to the guard box.
std::vector<UV> clip_polygon(std::vector<UV> poly);

}  // namespace dtmpc::plot::internal
