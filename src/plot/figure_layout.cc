// Figure::layout() (figure.h): margins that fit the tick labels, automatic
// and fixed axis ranges, equal aspect, and x ticks whose labels do not
// overlap.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <variant>

#include "dtmpc/plot/figure.h"

#include "axis_internal.h"
#include "clip.h"
#include "svg_text.h"

namespace dtmpc::plot {
namespace {

using internal::axis_within;
using internal::finite2;
using internal::kFontPx;
using internal::kMaxMagnitude;
using internal::kTickLengthPx;
using internal::text_width_px;
using internal::usable_span;

constexpr int kMinWidthPx = 160;
constexpr int kMinHeightPx = 120;
constexpr double kMapMargin = 0.03;  // equal-aspect automatic ranges: data extent + 3 %

// Extent of the drawable data along one axis.
struct Extent {
  bool valid = false;
  double min = 0.0;
  double max = 0.0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    v = std::clamp(v, -kMaxMagnitude, kMaxMagnitude);
    if (!valid) {
      min = max = v;
      valid = true;
    } else {
      min = std::min(min, v);
      max = std::max(max, v);
    }
  }
};

}  // namespace

PlotLayout Figure::layout(int width_px, int height_px) const {
  if (width_px < kMinWidthPx || height_px < kMinHeightPx) {
    throw std::invalid_argument("Figure: figure size " + std::to_string(width_px) + " x " +
                                std::to_string(height_px) + " px is below 160 x 120 px");
  }
  Extent ex;
  Extent ey;
  for (const Element& e : elements_) {
    if (const auto* s = std::get_if<Series>(&e)) {
      for (std::size_t i = 0; i < s->x.size(); ++i) {
        if (!finite2(s->x[i], s->y[i])) continue;
        ex.add(s->x[i]);
        ey.add(s->y[i]);
      }
    } else if (const auto* b = std::get_if<Band>(&e)) {
      for (std::size_t i = 0; i < b->x.size(); ++i) {
        if (!finite2(b->x[i], b->lower[i]) || !std::isfinite(b->upper[i])) continue;
        ex.add(b->x[i]);
        ey.add(b->lower[i]);
        ey.add(b->upper[i]);
      }
    } else if (const auto* p = std::get_if<Polygon>(&e)) {
      if (p->vertices.size() < 3) continue;
      for (const Point& v : p->vertices) {
        ex.add(v.x);
        ey.add(v.y);
      }
    } else if (const auto* r = std::get_if<Rule>(&e)) {
      (r->vertical ? ex : ey).add(r->value);
    }
  }

  PlotLayout out;
  out.width_px = width_px;
  out.height_px = height_px;
  const double top = title_.empty() ? 14.0 : 34.0;
  const double right = 18.0;
  const double tick_band = kTickLengthPx + 4.0 + kFontPx + 4.0;  // tick, gap, label, gap
  const double bottom = tick_band + (x_label_.empty() ? 6.0 : 20.0);
  const double w = width_px;
  const double h = height_px;

  auto base_axis = [&](bool fixed, double lo, double hi, const Extent& e, int target) {
    if (fixed) return axis_within(lo, hi, target);
    if (!e.valid) return nice_axis(0.0, 1.0, target);
    if (equal_aspect_ && usable_span(e.min, e.max)) {
      // Maps: a tight fit, since widening to nice bounds wastes the frame.
      const double pad = kMapMargin * (e.max - e.min);
      return axis_within(e.min - pad, e.max + pad, target);
    }
    return nice_axis(e.min, e.max, target);
  };

  auto compute = [&](double left) {
    out.plot_left_px = left;
    out.plot_top_px = top;
    out.plot_width_px = std::max(20.0, w - left - right);
    out.plot_height_px = std::max(20.0, h - top - bottom);
    const double pw = out.plot_width_px;
    const double ph = out.plot_height_px;
    const int y_target = std::clamp(static_cast<int>(ph / 50.0), 3, 8);
    for (int x_target = std::clamp(static_cast<int>(pw / 80.0), 3, 10); x_target >= 2; --x_target) {
      out.x = base_axis(has_x_range_, x_min_, x_max_, ex, x_target);
      out.y = base_axis(has_y_range_, y_min_, y_max_, ey, y_target);
      if (equal_aspect_) {
        const long double sx = pw / (static_cast<long double>(out.x.max) - out.x.min);
        const long double sy = ph / (static_cast<long double>(out.y.max) - out.y.min);
        if (sx > sy) {
          const long double c = 0.5L * (static_cast<long double>(out.x.min) + out.x.max);
          const long double half = 0.5L * pw / sy;
          out.x =
              axis_within(static_cast<double>(c - half), static_cast<double>(c + half), x_target);
        } else if (sy > sx) {
          const long double c = 0.5L * (static_cast<long double>(out.y.min) + out.y.max);
          const long double half = 0.5L * ph / sx;
          out.y =
              axis_within(static_cast<double>(c - half), static_cast<double>(c + half), y_target);
        }
      }
      // Stop once neighbouring x tick labels do not overlap.
      double widest = 0.0;
      for (const std::string& l : out.x.labels)
        widest = std::max(widest, text_width_px(l, kFontPx));
      if (widest + 8.0 <= out.x.step * out.x_scale()) break;
    }
  };
  auto left_for_labels = [&] {
    double widest = 0.0;
    for (const std::string& l : out.y.labels) widest = std::max(widest, text_width_px(l, kFontPx));
    return std::ceil(8.0 + (y_label_.empty() ? 0.0 : 18.0) + widest + kTickLengthPx + 4.0);
  };

  // The left margin fits the y tick labels, which depend on the range, which
  // (with equal aspect) depends on the margin: fit once, then only grow.
  double left = 48.0;
  compute(left);
  left = left_for_labels();
  compute(left);
  for (int pass = 0; pass < 3; ++pass) {
    const double needed = left_for_labels();
    if (needed <= left) break;
    left = needed;
    compute(left);
  }
  return out;
}

}  // namespace dtmpc::plot
