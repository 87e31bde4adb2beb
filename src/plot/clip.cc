// Clipping to the guard box (clip.h).

#include "clip.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

namespace dtmpc::plot::internal {

bool clip_segment(UV* a, UV* b) {
  const long double du = b->u - a->u;
  const long double dv = b->v - a->v;
  long double t0 = 0.0L;
  long double t1 = 1.0L;
  const std::array<long double, 4> p = {-du, du, -dv, dv};
  const std::array<long double, 4> q = {a->u - kGuardLo, kGuardHi - a->u, a->v - kGuardLo,
                                        kGuardHi - a->v};
  for (std::size_t i = 0; i < 4; ++i) {
    if (p[i] == 0.0L) {
      if (q[i] < 0.0L) return false;
      continue;
    }
    const long double r = q[i] / p[i];
    if (p[i] < 0.0L) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
  }
  const UV start{a->u + t0 * du, a->v + t0 * dv};
  const UV end{a->u + t1 * du, a->v + t1 * dv};
  *a = start;
  *b = end;
  return true;
}

std::vector<std::vector<UV>> clip_polyline(const std::vector<UV>& run) {
  std::vector<std::vector<UV>> out;
  if (std::all_of(run.begin(), run.end(), in_guard)) {
    out.push_back(run);
    return out;
  }
  std::vector<UV> current;
  auto flush = [&] {
    if (!current.empty()) out.push_back(std::move(current));
    current.clear();
  };
  if (run.size() == 1) return out;  // a single point outside the guard box
  for (std::size_t i = 0; i + 1 < run.size(); ++i) {
    UV a = run[i];
    UV b = run[i + 1];
    if (!clip_segment(&a, &b)) {
      flush();
      continue;
    }
    const bool entered = a.u != run[i].u || a.v != run[i].v;
    if (entered || current.empty()) {
      flush();
      current.push_back(a);
    }
    current.push_back(b);
    if (b.u != run[i + 1].u || b.v != run[i + 1].v) flush();
  }
  flush();
  return out;
}

std::vector<UV> clip_polygon(std::vector<UV> poly) {
  if (std::all_of(poly.begin(), poly.end(), in_guard)) return poly;
  // Edge e: 0 u >= lo, 1 u <= hi, 2 v >= lo, 3 v <= hi.
  auto inside = [](const UV& p, int e) {
    switch (e) {
      case 0:
        return p.u >= kGuardLo;
      case 1:
        return p.u <= kGuardHi;
      case 2:
        return p.v >= kGuardLo;
      default:
        return p.v <= kGuardHi;
    }
  };
  auto intersect = [](const UV& a, const UV& b, int e) {
    const bool vertical = e < 2;
    const long double bound = (e % 2 == 0) ? kGuardLo : kGuardHi;
    const long double t = vertical ? (bound - a.u) / (b.u - a.u) : (bound - a.v) / (b.v - a.v);
    return UV{a.u + t * (b.u - a.u), a.v + t * (b.v - a.v)};
  };
  for (int e = 0; e < 4 && !poly.empty(); ++e) {
    std::vector<UV> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const UV& cur = poly[i];
      const UV& prev = poly[(i + poly.size() - 1) % poly.size()];
      const bool cur_in = inside(cur, e);
      const bool prev_in = inside(prev, e);
      if (cur_in) {
        if (!prev_in) out.push_back(intersect(prev, cur, e));
        out.push_back(cur);
      } else if (prev_in) {
        out.push_back(intersect(prev, cur, e));
      }
    }
    poly = std::move(out);
  }
  return poly;
}

}  // namespace dtmpc::plot::internal
