// CommonRoad shapes as boxes of the planner's object model (commonroad/covering.h).

#include "dtmpc/commonroad/covering.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dtmpc::commonroad {
namespace {

using Vec = Eigen::Vector2d;

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

// Andrew's monotone chain, counter-clockwise, no collinear points.
std::vector<Vec> convex_hull(std::vector<Vec> p) {
  std::sort(p.begin(), p.end(), [](const Vec& a, const Vec& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Vec> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double signed_area(const std::vector<Vec>& p) {
  double a2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a2 += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a2;
}

// The polygon (any simple polygon) cut to the slab lo <= (p - o) . u <= hi:
// Sutherland-Hodgman against both lines. For a non-convex polygon the result
// may hold edges along the cut lines between pieces; its bounding box still
// contains the polygon's part in the slab.
std::vector<Vec> clip_slab(const std::vector<Vec>& poly, const Vec& o, const Vec& u, double lo,
                           double hi) {
  auto clip = [&](const std::vector<Vec>& in, double bound, double sign) {
    std::vector<Vec> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Vec& a = in[i];
      const Vec& b = in[(i + 1) % in.size()];
      const double fa = sign * ((a - o).dot(u) - bound), fb = sign * ((b - o).dot(u) - bound);
      if (fa >= 0.0) out.push_back(a);
      if ((fa >= 0.0) != (fb >= 0.0)) out.push_back(a + fa / (fa - fb) * (b - a));
    }
    return out;
  };
  return clip(clip(poly, lo, 1.0), hi, -1.0);
}

}  // namespace

double ellipse_excess_m(double length_m, double width_m) {
  return (std::sqrt(2.0) - 1.0) * 0.5 * std::max(length_m, width_m);
}

Box bounding_box(const std::vector<Eigen::Vector2d>& points) {
  const std::vector<Vec> hull = convex_hull(points);
  Box best;
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-12) continue;
    const Vec u = e.normalized(), v(-u.y(), u.x());
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
    for (const Vec& p : hull) {
      a0 = std::min(a0, p.dot(u));
      a1 = std::max(a1, p.dot(u));
      b0 = std::min(b0, p.dot(v));
      b1 = std::max(b1, p.dot(v));
    }
    const double area = (a1 - a0) * (b1 - b0);
    if (area < best_area - 1e-12) {
      best_area = area;
      const Vec c = 0.5 * (a0 + a1) * u + 0.5 * (b0 + b1) * v;
      if (a1 - a0 >= b1 - b0) {
        best = {c, std::atan2(u.y(), u.x()), a1 - a0, b1 - b0};
      } else {
        best = {c, std::atan2(v.y(), v.x()), b1 - b0, a1 - a0};
      }
    }
  }
  if (!std::isfinite(best_area)) {  // degenerate: all points (nearly) equal
    best.center = points.empty() ? Vec::Zero() : points.front();
    best.length_m = best.width_m = 1e-3;
  }
  best.length_m = std::max(best.length_m, 1e-3);
  best.width_m = std::max(best.width_m, 1e-3);
  return best;
}

Cover cover_moving(const Region& region) {
  Cover out;
  if (region.kind == Region::Kind::kCircle) return cover_region(region);
  const Box b = bounding_box(region.vertices);
  const double fill = std::abs(signed_area(region.vertices)) / (b.length_m * b.width_m);
  out.boxes.push_back(b);
  out.max_excess_m =
      ellipse_excess_m(b.length_m, b.width_m) + (1.0 - std::min(1.0, fill)) * b.width_m;
  return out;
}

Cover cover_region(const Region& region) {
  Cover out;
  if (region.kind == Region::Kind::kCircle) {
    const double d = 2.0 * region.radius_m;
    out.boxes.push_back({region.center, 0.0, d, d});
    out.max_excess_m = (std::sqrt(2.0) - 1.0) * region.radius_m;  // the ellipse: radius sqrt(2) r
    return out;
  }
  const std::vector<Vec>& poly = region.vertices;
  const Box obb = bounding_box(poly);
  const double fill = std::abs(signed_area(poly)) / (obb.length_m * obb.width_m);
  const Vec u(std::cos(obb.heading_rad), std::sin(obb.heading_rad)), v(-u.y(), u.x());
  if (obb.length_m <= kMaxPieceM) {
    out.boxes.push_back(obb);
    // Unfilled box area, as the depth of a strip along the longer side.
    out.max_excess_m =
        ellipse_excess_m(obb.length_m, obb.width_m) + (1.0 - std::min(1.0, fill)) * obb.width_m;
    return out;
  }
  if (obb.width_m <= 2.0 * kStripDepthM) {
    // Slices across the length: each the bounding rectangle (in the box's
    // frame) of the polygon's part in it.
    const int n = static_cast<int>(std::ceil(obb.length_m / kStripLengthM));
    const double step = obb.length_m / n;
    const Vec o = obb.center - 0.5 * obb.length_m * u;
    for (int k = 0; k < n; ++k) {
      const std::vector<Vec> part = clip_slab(poly, o, u, k * step, (k + 1) * step);
      if (part.size() < 3) continue;
      double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
      for (const Vec& p : part) {
        a0 = std::min(a0, (p - o).dot(u));
        a1 = std::max(a1, (p - o).dot(u));
        b0 = std::min(b0, (p - o).dot(v));
        b1 = std::max(b1, (p - o).dot(v));
      }
      if (a1 - a0 < 1e-6) continue;
      const Box b{o + 0.5 * (a0 + a1) * u + 0.5 * (b0 + b1) * v, obb.heading_rad,
                  std::max(a1 - a0, 1e-3), std::max(b1 - b0, 1e-3)};
      out.max_excess_m = std::max(out.max_excess_m, ellipse_excess_m(b.length_m, b.width_m));
      out.boxes.push_back(b);
    }
    out.max_excess_m += (1.0 - std::min(1.0, fill)) * obb.width_m;
    return out;
  }
  // Boundary strips on the inside of every edge.
  out.boundary_only = true;
  const double orientation = signed_area(poly) >= 0.0 ? 1.0 : -1.0;  // interior on the left if > 0
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec a = poly[i], b = poly[(i + 1) % poly.size()];
    const double len = (b - a).norm();
    if (len < 1e-9) continue;
    const Vec e = (b - a) / len;
    const Vec inward = orientation * Vec(-e.y(), e.x());
    const int n = static_cast<int>(std::ceil(len / kStripLengthM));
    const double piece = len / n;
    for (int k = 0; k < n; ++k) {
      const Vec mid = a + (k + 0.5) * piece * e + 0.5 * kStripDepthM * inward;
      out.boxes.push_back({mid, std::atan2(e.y(), e.x()), piece, kStripDepthM});
      out.max_excess_m = std::max(out.max_excess_m, ellipse_excess_m(piece, kStripDepthM));
    }
  }
  return out;
}

}  // namespace dtmpc::commonroad
