// Obstacle occupancies and 2-D region tests (commonroad/occupancy.h).

#include "dtmpc/commonroad/occupancy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dtmpc/core/geometry.h"

namespace dtmpc::commonroad {
namespace {

using Vec = Eigen::Vector2d;

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec turned(const Vec& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

double signed_area(const std::vector<Vec>& p) {
  double a2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a2 += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a2;
}

// Axis-aligned bounding box [min, max] of a region.
std::pair<Vec, Vec> bounds(const Region& r) {
  if (r.kind == Region::Kind::kCircle) {
    const Vec d(r.radius_m, r.radius_m);
    return {r.center - d, r.center + d};
  }
  Vec lo = r.vertices.front(), hi = r.vertices.front();
  for (const Vec& v : r.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

bool boxes_apart(const std::pair<Vec, Vec>& a, const std::pair<Vec, Vec>& b, double gap = 0.0) {
  return a.first.x() > b.second.x() + gap || b.first.x() > a.second.x() + gap ||
         a.first.y() > b.second.y() + gap || b.first.y() > a.second.y() + gap;
}

double point_segment_distance(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double segment_distance(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

// Inside or on the boundary of a simple polygon.
bool in_polygon(const Vec& p, const std::vector<Vec>& poly) {
  if (point_in_polygon(p, poly)) return true;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]) <= 1e-9) return true;
  }
  return false;
}

double polygon_edge_distance(const Vec& p, const std::vector<Vec>& poly) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return d;
}

// Axis-aligned bounding box size (length along x, width along y) of a shape
// in its own frame: shapely_object.bounds of commonroad-io.
std::pair<double, double> shape_bounds(const Shape& shape) {
  Vec lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec hi = -lo;
  for (const Region& r : regions_of(shape)) {
    const auto [a, b] = bounds(r);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  return {hi.x() - lo.x(), hi.y() - lo.y()};
}

// The convex polygon `poly` (counter-clockwise) cut to the left of the
// directed line a -> b (kept: cross(b - a, p - a) >= 0).
std::vector<Vec> clip_left(const std::vector<Vec>& poly, const Vec& a, const Vec& b) {
  std::vector<Vec> out;
  const Vec d = b - a;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec& p = poly[i];
    const Vec& q = poly[(i + 1) % poly.size()];
    const double sp = cross(d, p - a), sq = cross(d, q - a);
    if (sp >= 0.0) out.push_back(p);
    if ((sp >= 0.0) != (sq >= 0.0)) {
      const double t = sp / (sp - sq);
      out.push_back(p + t * (q - p));
    }
  }
  return out;
}

std::vector<Vec> counter_clockwise(std::vector<Vec> p) {
  if (signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
  return p;
}

}  // namespace

std::vector<Eigen::Vector2d> rectangle_corners(double length_m, double width_m,
                                               const Eigen::Vector2d& center,
                                               double orientation_rad) {
  const Vec u(std::cos(orientation_rad), std::sin(orientation_rad));
  const Vec v(-u.y(), u.x());
  const double a = 0.5 * length_m, b = 0.5 * width_m;
  return {center + a * u + b * v, center - a * u + b * v, center - a * u - b * v,
          center + a * u - b * v};
}

Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& p) {
  double a2 = 0.0;
  Vec c = Vec::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec& u = p[i];
    const Vec& w = p[(i + 1) % p.size()];
    const double k = cross(u, w);
    a2 += k;
    c += k * (u + w);
  }
  if (std::abs(a2) < 1e-15) {
    Vec m = Vec::Zero();
    for (const Vec& u : p) m += u / static_cast<double>(p.size());
    return m;
  }
  return c / (3.0 * a2);
}

Region region_of(const ShapePart& part) {
  Region r;
  switch (part.kind) {
    case ShapePart::Kind::kRectangle:
      r.vertices =
          rectangle_corners(part.length_m, part.width_m, part.center, part.orientation_rad);
      break;
    case ShapePart::Kind::kCircle:
      r.kind = Region::Kind::kCircle;
      r.center = part.center;
      r.radius_m = part.radius_m;
      break;
    case ShapePart::Kind::kPolygon:
      r.vertices = part.vertices;
      break;
  }
  return r;
}

Regions regions_of(const Shape& shape) {
  Regions out;
  for (const ShapePart& p : shape) out.push_back(region_of(p));
  return out;
}

Regions placed(const Shape& shape, const Eigen::Vector2d& p, double psi) {
  Regions out;
  for (const ShapePart& part : shape) {
    ShapePart q = part;
    switch (part.kind) {
      case ShapePart::Kind::kRectangle:
        q.center = part.center + p;
        q.orientation_rad = part.orientation_rad + psi;
        break;
      case ShapePart::Kind::kCircle:
        q.center = part.center + p;
        break;
      case ShapePart::Kind::kPolygon: {
        const Vec g = polygon_centroid(part.vertices);
        for (Vec& v : q.vertices) v = g + turned(v - g, psi) + p;
        break;
      }
    }
    out.push_back(region_of(q));
  }
  return out;
}

Regions state_occupancy(const Shape& shape, const ObstacleState& s) {
  if (!s.uncertain()) return placed(shape, s.position, s.orientation_rad);
  if (shape.size() != 1) {
    throw std::invalid_argument("the occupancy of an uncertain state needs a single shape");
  }
  const auto [l_v, w_v] = shape_bounds(shape);
  const double psi_d = s.orientation_rad;
  const double dpsi = s.orientation_interval
                          ? 0.5 * (s.orientation_interval->hi - s.orientation_interval->lo)
                          : 0.0;
  double l_s = 0.0, w_s = 0.0;
  Vec center = s.position;
  if (s.position_region) {
    const ShapePart& r = s.position_region->front();
    if (r.kind == ShapePart::Kind::kCircle) {
      l_s = w_s = 2.0 * r.radius_m;
    } else {
      // The region turned by -psi_d about its centre, then its bounding box.
      Shape turned_region = {r};
      Vec c = r.kind == ShapePart::Kind::kRectangle ? r.center : polygon_centroid(r.vertices);
      const Regions t = placed(turned_region, Vec::Zero(), -psi_d);
      const auto [lo, hi] = bounds(t.front());
      l_s = hi.x() - lo.x();
      w_s = hi.y() - lo.y();
      center = c;
    }
    if (r.kind == ShapePart::Kind::kCircle) center = r.center;
  }
  const double dl = std::min(dpsi, std::atan(w_v / l_v));
  const double dw = std::min(dpsi, std::atan(l_v / w_v));
  const double l_psi = std::abs((1.0 - std::cos(dl)) * l_v - std::sin(dl) * w_v);
  const double w_psi = std::abs((1.0 - std::cos(dw)) * w_v - std::sin(dw) * l_v);
  Region out;
  out.vertices = rectangle_corners(l_s + l_v + l_psi, w_s + w_v + w_psi, center, psi_d);
  return {out};
}

std::optional<Regions> occupancy_at(const Obstacle& o, int t) {
  if (!o.dynamic) return state_occupancy(o.shape, o.initial);
  if (t < o.initial.time_step) return std::nullopt;
  if (!o.occupancies.empty()) {
    if (t < o.occupancies.front().first_step) return state_occupancy(o.shape, o.initial);
    if (t > o.occupancies.back().last_step) return std::nullopt;
    // The last occupancy starting at or before t.
    const auto it =
        std::upper_bound(o.occupancies.begin(), o.occupancies.end(), t,
                         [](int step, const Occupancy& oc) { return step < oc.first_step; });
    return regions_of(std::prev(it)->shape);
  }
  if (o.trajectory.empty() || t < o.trajectory.front().time_step) {
    if (o.trajectory.empty() && t > o.initial.time_step) return std::nullopt;
    return state_occupancy(o.shape, o.initial);
  }
  if (t > o.trajectory.back().time_step) return std::nullopt;
  const auto it =
      std::upper_bound(o.trajectory.begin(), o.trajectory.end(), t,
                       [](int step, const ObstacleState& s) { return step < s.time_step; });
  return state_occupancy(o.shape, *std::prev(it));
}

bool regions_overlap(const Region& a, const Region& b) {
  if (boxes_apart(bounds(a), bounds(b))) return false;
  using K = Region::Kind;
  if (a.kind == K::kCircle && b.kind == K::kCircle) {
    return (a.center - b.center).norm() <= a.radius_m + b.radius_m;
  }
  if (a.kind == K::kCircle || b.kind == K::kCircle) {
    const Region& c = a.kind == K::kCircle ? a : b;
    const Region& p = a.kind == K::kCircle ? b : a;
    return in_polygon(c.center, p.vertices) ||
           polygon_edge_distance(c.center, p.vertices) <= c.radius_m;
  }
  const auto& pa = a.vertices;
  const auto& pb = b.vertices;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    for (std::size_t j = 0; j < pb.size(); ++j) {
      if (segments_intersect(pa[i], pa[(i + 1) % pa.size()], pb[j], pb[(j + 1) % pb.size()])) {
        return true;
      }
    }
  }
  return in_polygon(pa.front(), pb) || in_polygon(pb.front(), pa);
}

bool regions_overlap(const Regions& a, const Regions& b) {
  for (const Region& x : a) {
    for (const Region& y : b) {
      if (regions_overlap(x, y)) return true;
    }
  }
  return false;
}

double region_distance(const Region& a, const Region& b) {
  if (regions_overlap(a, b)) return 0.0;
  using K = Region::Kind;
  if (a.kind == K::kCircle && b.kind == K::kCircle) {
    return (a.center - b.center).norm() - a.radius_m - b.radius_m;
  }
  if (a.kind == K::kCircle || b.kind == K::kCircle) {
    const Region& c = a.kind == K::kCircle ? a : b;
    const Region& p = a.kind == K::kCircle ? b : a;
    return polygon_edge_distance(c.center, p.vertices) - c.radius_m;
  }
  double d = std::numeric_limits<double>::infinity();
  const auto& pa = a.vertices;
  const auto& pb = b.vertices;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    for (std::size_t j = 0; j < pb.size(); ++j) {
      d = std::min(
          d, segment_distance(pa[i], pa[(i + 1) % pa.size()], pb[j], pb[(j + 1) % pb.size()]));
    }
  }
  return d;
}

double region_distance(const Regions& a, const Regions& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const Region& x : a) {
    for (const Region& y : b) d = std::min(d, region_distance(x, y));
  }
  return d;
}

double uncovered_area(const std::vector<Eigen::Vector2d>& polygon,
                      const std::vector<std::vector<Eigen::Vector2d>>& pieces) {
  std::vector<std::vector<Vec>> rest = {counter_clockwise(polygon)};
  Region whole;
  whole.vertices = polygon;
  const auto box = bounds(whole);
  for (const std::vector<Vec>& raw : pieces) {
    if (raw.size() < 3 || std::abs(signed_area(raw)) < 1e-12) continue;
    Region r;
    r.vertices = raw;
    if (boxes_apart(box, bounds(r))) continue;
    // Without repeated vertices: a zero-length edge would cut nothing off and
    // keep the part on both sides.
    std::vector<Vec> piece;
    for (const Vec& v : counter_clockwise(raw)) {
      if (piece.empty() || (v - piece.back()).norm() > 1e-9) piece.push_back(v);
    }
    while (piece.size() > 1 && (piece.back() - piece.front()).norm() <= 1e-9) piece.pop_back();
    if (piece.size() < 3) continue;
    std::vector<std::vector<Vec>> next;
    for (std::vector<Vec> part : rest) {
      // part \ piece = the union over the piece's edges k of part cut to the
      // outside of edge k and the inside of edges 0..k-1.
      for (std::size_t k = 0; k < piece.size() && part.size() >= 3; ++k) {
        const Vec& a = piece[k];
        const Vec& b = piece[(k + 1) % piece.size()];
        std::vector<Vec> outside = clip_left(part, b, a);
        if (outside.size() >= 3 && std::abs(signed_area(outside)) > 1e-14) {
          next.push_back(std::move(outside));
        }
        part = clip_left(part, a, b);
      }
    }
    rest = std::move(next);
    if (rest.empty()) return 0.0;
  }
  double area = 0.0;
  for (const std::vector<Vec>& p : rest) area += std::abs(signed_area(p));
  return area;
}

}  // namespace dtmpc::commonroad
