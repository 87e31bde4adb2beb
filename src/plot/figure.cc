// Figure configuration and elements (figure.h): every argument is checked
// here, so rendering never meets an invalid style.

#include "dtmpc/plot/figure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "dtmpc/io/atomic_file.h"
#include "dtmpc/plot/format.h"

#include "axis_internal.h"
#include "clip.h"

namespace dtmpc::plot {
namespace {

using internal::check_range;
using internal::finite2;

constexpr int kEllipseVertices = 96;

// Style numbers end up in the SVG, so they must be finite.
void check_style_number(double v, bool positive, const char* what, const char* field) {
  if (!std::isfinite(v) || v < 0.0 || (positive && v == 0.0)) {
    throw std::invalid_argument(std::string(what) + ": " + field + " must be finite and " +
                                (positive ? "positive" : "non-negative") + ", got " +
                                format_number(v, 6));
  }
}

void check_opacity(double opacity, const char* what) {
  if (!(opacity >= 0.0 && opacity <= 1.0)) {
    throw std::invalid_argument(std::string(what) + ": opacity must be in [0, 1], got " +
                                format_number(opacity, 6));
  }
}

std::string axis_title(const std::string& label, const std::string& unit) {
  if (unit.empty()) return label;
  return label + " [" + unit + "]";
}

bool is_xml_name(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s.front())) return false;
  return std::all_of(s.begin(), s.end(),
                     [&](char c) { return alpha(c) || digit(c) || c == '-' || c == '.'; });
}

}  // namespace

Figure& Figure::set_title(std::string title) {
  title_ = std::move(title);
  return *this;
}

Figure& Figure::set_x_label(std::string label, std::string unit) {
  x_label_ = axis_title(label, unit);
  return *this;
}

Figure& Figure::set_y_label(std::string label, std::string unit) {
  y_label_ = axis_title(label, unit);
  return *this;
}

Figure& Figure::set_x_range(double min, double max) {
  check_range(min, max, "Figure::set_x_range");
  has_x_range_ = true;
  x_min_ = min;
  x_max_ = max;
  return *this;
}

Figure& Figure::set_y_range(double min, double max) {
  check_range(min, max, "Figure::set_y_range");
  has_y_range_ = true;
  y_min_ = min;
  y_max_ = max;
  return *this;
}

Figure& Figure::set_equal_aspect(bool equal) {
  equal_aspect_ = equal;
  return *this;
}

Figure& Figure::set_legend(LegendPosition position) {
  legend_ = position;
  return *this;
}

Figure& Figure::set_grid(bool grid) {
  grid_ = grid;
  return *this;
}

Figure& Figure::set_id_prefix(std::string prefix) {
  if (!is_xml_name(prefix)) {
    throw std::invalid_argument("Figure::set_id_prefix: '" + prefix + "' is not a valid XML name");
  }
  id_prefix_ = std::move(prefix);
  return *this;
}

Figure& Figure::add_line(Series series) {
  if (series.x.size() != series.y.size()) {
    throw std::invalid_argument("Figure::add_line: series '" + series.label + "' has " +
                                std::to_string(series.x.size()) + " x and " +
                                std::to_string(series.y.size()) + " y values");
  }
  if (!(series.width > 0.0) || !std::isfinite(series.width)) {
    throw std::invalid_argument("Figure::add_line: series '" + series.label +
                                "' needs a positive finite width");
  }
  if (series.color.empty()) series.color = std::string(palette_color(auto_colors_++));
  elements_.emplace_back(std::move(series));
  return *this;
}

Figure& Figure::add_band(Band band) {
  if (band.lower.size() != band.x.size() || band.upper.size() != band.x.size()) {
    throw std::invalid_argument("Figure::add_band: band '" + band.label +
                                "' needs x, lower and upper of equal length");
  }
  check_opacity(band.opacity, "Figure::add_band");
  if (band.color.empty()) band.color = std::string(palette_color(auto_colors_++));
  elements_.emplace_back(std::move(band));
  return *this;
}

Figure& Figure::add_polygon(std::vector<Point> vertices, ShapeStyle style) {
  check_opacity(style.opacity, "Figure::add_polygon");
  check_style_number(style.stroke_width, false, "Figure::add_polygon", "stroke_width");
  std::erase_if(vertices, [](const Point& p) { return !finite2(p.x, p.y); });
  elements_.emplace_back(Polygon{std::move(vertices), std::move(style)});
  return *this;
}

Figure& Figure::add_ellipse(double cx, double cy, double semi_major, double semi_minor,
                            double heading, ShapeStyle style) {
  if (!(semi_major >= 0.0) || !(semi_minor >= 0.0) || !std::isfinite(semi_major) ||
      !std::isfinite(semi_minor)) {
    throw std::invalid_argument("Figure::add_ellipse: semi-axes must be finite and >= 0");
  }
  check_opacity(style.opacity, "Figure::add_ellipse");
  if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(heading)) return *this;
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  std::vector<Point> vertices;
  vertices.reserve(kEllipseVertices);
  for (int i = 0; i < kEllipseVertices; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kEllipseVertices;
    const double ex = semi_major * std::cos(a);
    const double ey = semi_minor * std::sin(a);
    vertices.push_back({cx + c * ex - s * ey, cy + s * ex + c * ey});
  }
  return add_polygon(std::move(vertices), std::move(style));
}

Figure& Figure::add_circle(double cx, double cy, double radius, ShapeStyle style) {
  return add_ellipse(cx, cy, radius, radius, 0.0, std::move(style));
}

Figure& Figure::add_vertical_line(double x, std::string label, RuleStyle style) {
  check_style_number(style.width, true, "Figure::add_vertical_line", "width");
  if (std::isfinite(x)) elements_.emplace_back(Rule{true, x, std::move(label), std::move(style)});
  return *this;
}

Figure& Figure::add_horizontal_line(double y, std::string label, RuleStyle style) {
  check_style_number(style.width, true, "Figure::add_horizontal_line", "width");
  if (std::isfinite(y)) elements_.emplace_back(Rule{false, y, std::move(label), std::move(style)});
  return *this;
}

Figure& Figure::add_text(double x, double y, std::string text, TextStyle style) {
  check_style_number(style.size_px, true, "Figure::add_text", "size_px");
  if (!finite2(style.dx_px, style.dy_px)) {
    throw std::invalid_argument("Figure::add_text: dx_px and dy_px must be finite");
  }
  if (finite2(x, y)) elements_.emplace_back(Text{{x, y}, std::move(text), std::move(style)});
  return *this;
}

bool Figure::empty() const {
  for (const Element& e : elements_) {
    if (const auto* s = std::get_if<Series>(&e)) {
      for (std::size_t i = 0; i < s->x.size(); ++i) {
        if (finite2(s->x[i], s->y[i])) return false;
      }
    } else if (const auto* b = std::get_if<Band>(&e)) {
      for (std::size_t i = 0; i < b->x.size(); ++i) {
        if (finite2(b->x[i], b->lower[i]) && std::isfinite(b->upper[i])) return false;
      }
    } else if (const auto* p = std::get_if<Polygon>(&e)) {
      if (p->vertices.size() >= 3) return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// Files

void write_svg_atomically(const std::string& path, const std::string& svg) {
  write_file_atomically(path, svg);
}

}  // namespace dtmpc::plot
