// Figure::to_svg() (figure.h): one standalone SVG document in the drawing
// order the header documents (background, grid, data clipped to the axes,
// frame, ticks, labels, annotations, legend). Data is mapped to normalised
// axes coordinates, clipped numerically to the guard box (clip.h) and only
// then to pixels, so no non-finite or huge coordinate is ever written.

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"

#include "clip.h"
#include "svg_text.h"

namespace dtmpc::plot {

using internal::attr;
using internal::clip_polygon;
using internal::clip_polyline;
using internal::dash_array;
using internal::finite2;
using internal::in_guard;
using internal::kFontFamily;
using internal::kFontPx;
using internal::kTickLengthPx;
using internal::num;
using internal::paint;
using internal::px;
using internal::text_element;
using internal::text_width_px;
using internal::UV;

class Figure::SvgRenderer {
 public:
  SvgRenderer(const Figure& figure, int width_px, int height_px)
      : f_(figure),
        width_px_(width_px),
        height_px_(height_px),
        layout_(figure.layout(width_px, height_px)),
        left_(layout_.plot_left_px),
        top_(layout_.plot_top_px),
        right_(left_ + layout_.plot_width_px),
        bottom_(top_ + layout_.plot_height_px),
        x_span_(static_cast<long double>(layout_.x.max) - layout_.x.min),
        y_span_(static_cast<long double>(layout_.y.max) - layout_.y.min) {}

  std::string render() {
    svg_.reserve(16384);
    header();
    grid();
    data();
    frame_and_ticks();
    labels();
    annotations();
    legend();
    svg_ += "</svg>\n";
    return std::move(svg_);
  }

 private:
  // --- Coordinates

  UV to_uv(double x, double y) const {
    return UV{(static_cast<long double>(x) - layout_.x.min) / x_span_,
              (static_cast<long double>(y) - layout_.y.min) / y_span_};
  }
  double px_x(long double u) const {
    return static_cast<double>(left_ + u * static_cast<long double>(layout_.plot_width_px));
  }
  double px_y(long double v) const {
    return static_cast<double>(bottom_ - v * static_cast<long double>(layout_.plot_height_px));
  }
  std::string points_attr(const std::vector<UV>& pts) const {
    std::string s = " points=\"";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i > 0) s += ' ';
      s += px(px_x(pts[i].u)) + "," + px(px_y(pts[i].v));
    }
    return s + "\"";
  }
  static std::string shape_paint(const ShapeStyle& st) {
    const std::string fill = st.fill.empty() ? "none" : st.fill;
    const std::string stroke = st.stroke.empty() ? "none" : st.stroke;
    std::string s = attr("fill", fill);
    if (fill != "none" && st.opacity < 1.0) s += attr("fill-opacity", num(st.opacity));
    s += attr("stroke", stroke);
    if (stroke != "none") {
      s += attr("stroke-width", num(st.stroke_width));
      if (st.dashed) s += attr("stroke-dasharray", dash_array(st.stroke_width));
    }
    return s;
  }

  // --- Document parts, in drawing order

  void header() {
    svg_ += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
    svg_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
            std::to_string(width_px_) + "\" height=\"" + std::to_string(height_px_) +
            "\" viewBox=\"0 0 " + std::to_string(width_px_) + " " + std::to_string(height_px_) +
            "\"" + attr("font-family", kFontFamily) + " font-size=\"" + num(kFontPx) + "\">\n";
    if (!f_.title_.empty()) svg_ += "<title>" + xml_escape(f_.title_) + "</title>\n";
    svg_ += "<defs><clipPath id=\"" + clip_id() + "\"><rect x=\"" + px(left_) + "\" y=\"" +
            px(top_) + "\" width=\"" + px(layout_.plot_width_px) + "\" height=\"" +
            px(layout_.plot_height_px) + "\"/></clipPath></defs>\n";
    svg_ += "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" + std::to_string(width_px_) +
            "\" height=\"" + std::to_string(height_px_) + "\" fill=\"#ffffff\"/>\n";
  }

  std::string clip_id() const { return f_.id_prefix_ + "-clip"; }

  void grid() {
    if (!f_.grid_) return;
    svg_ += "<g class=\"grid\" stroke=\"#e5e5e5\" stroke-width=\"1\">\n";
    for (double t : layout_.x.ticks) {
      const std::string x = px(layout_.to_px_x(t));
      svg_ += "<line x1=\"" + x + "\" y1=\"" + px(top_) + "\" x2=\"" + x + "\" y2=\"" +
              px(bottom_) + "\"/>\n";
    }
    for (double t : layout_.y.ticks) {
      const std::string y = px(layout_.to_px_y(t));
      svg_ += "<line x1=\"" + px(left_) + "\" y1=\"" + y + "\" x2=\"" + px(right_) + "\" y2=\"" +
              y + "\"/>\n";
    }
    svg_ += "</g>\n";
  }

  // Data, clipped to the axes; rule labels go to overlay_, drawn unclipped
  // with the annotations.
  void data() {
    svg_ += "<g class=\"data\" clip-path=\"url(#" + clip_id() + ")\">\n";
    for (const Element& element : f_.elements_) {
      if (const auto* s = std::get_if<Series>(&element)) {
        series(*s);
      } else if (const auto* b = std::get_if<Band>(&element)) {
        band(*b);
      } else if (const auto* p = std::get_if<Polygon>(&element)) {
        polygon(*p);
      } else if (const auto* r = std::get_if<Rule>(&element)) {
        rule(*r);
      }
    }
    svg_ += "</g>\n";
  }

  void series(const Series& s) {
    svg_ += "<g class=\"series\">";
    if (!s.label.empty()) svg_ += "<title>" + xml_escape(s.label) + "</title>";
    svg_ += "\n";
    const std::string stroke = attr("stroke", s.color) + " stroke-width=\"" + num(s.width) + "\"" +
                               (s.dashed ? attr("stroke-dasharray", dash_array(s.width)) : "");
    std::vector<std::vector<UV>> runs(1);
    std::vector<UV> marks;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite2(s.x[i], s.y[i])) {
        if (!runs.back().empty()) runs.emplace_back();
        continue;
      }
      runs.back().push_back(to_uv(s.x[i], s.y[i]));
      if (s.markers && in_guard(runs.back().back())) marks.push_back(runs.back().back());
    }
    for (const std::vector<UV>& run : runs) {
      for (const std::vector<UV>& piece : clip_polyline(run)) {
        if (piece.empty()) continue;
        if (piece.size() == 1) {
          svg_ += "<circle cx=\"" + px(px_x(piece[0].u)) + "\" cy=\"" + px(px_y(piece[0].v)) +
                  "\" r=\"" + num(s.width) + "\"" + attr("fill", s.color) + "/>\n";
        } else {
          svg_ += "<polyline fill=\"none\"" + stroke +
                  " stroke-linejoin=\"round\" stroke-linecap=\"round\"" + points_attr(piece) +
                  "/>\n";
        }
      }
    }
    if (!marks.empty()) {
      svg_ += "<g class=\"markers\"" + attr("fill", s.color) + ">\n";
      const std::string r = num(std::max(2.0, 1.6 * s.width));
      for (const UV& m : marks) {
        svg_ +=
            "<circle cx=\"" + px(px_x(m.u)) + "\" cy=\"" + px(px_y(m.v)) + "\" r=\"" + r + "\"/>\n";
      }
      svg_ += "</g>\n";
    }
    svg_ += "</g>\n";
  }

  void band(const Band& b) {
    std::vector<std::pair<std::vector<UV>, std::vector<UV>>> runs(1);
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      if (!finite2(b.x[i], b.lower[i]) || !std::isfinite(b.upper[i])) {
        if (!runs.back().first.empty()) runs.emplace_back();
        continue;
      }
      runs.back().first.push_back(to_uv(b.x[i], b.upper[i]));
      runs.back().second.push_back(to_uv(b.x[i], b.lower[i]));
    }
    svg_ += "<g class=\"band\">";
    if (!b.label.empty()) svg_ += "<title>" + xml_escape(b.label) + "</title>";
    svg_ += "\n";
    for (auto& [upper, lower] : runs) {
      if (upper.size() < 2) continue;
      std::vector<UV> poly = std::move(upper);
      poly.insert(poly.end(), lower.rbegin(), lower.rend());
      poly = clip_polygon(std::move(poly));
      if (poly.size() < 3) continue;
      svg_ += "<polygon" + attr("fill", b.color) + " fill-opacity=\"" + num(b.opacity) +
              "\" stroke=\"none\"" + points_attr(poly) + "/>\n";
    }
    svg_ += "</g>\n";
  }

  void polygon(const Polygon& p) {
    if (p.vertices.size() < 3) return;
    std::vector<UV> poly;
    poly.reserve(p.vertices.size());
    for (const Point& v : p.vertices) poly.push_back(to_uv(v.x, v.y));
    poly = clip_polygon(std::move(poly));
    if (poly.size() < 3) return;
    svg_ += "<polygon" + shape_paint(p.style) + " stroke-linejoin=\"round\"" + points_attr(poly) +
            "/>\n";
  }

  void rule(const Rule& r) {
    const UV at = r.vertical ? to_uv(r.value, layout_.y.min) : to_uv(layout_.x.min, r.value);
    const long double pos = r.vertical ? at.u : at.v;
    if (pos < -1e-9L || pos > 1.0L + 1e-9L) return;
    const std::string style =
        attr("stroke", r.style.color) + " stroke-width=\"" + num(r.style.width) + "\"" +
        (r.style.dashed ? attr("stroke-dasharray", dash_array(r.style.width)) : "");
    const std::string label_style = attr("fill", r.style.color);
    if (r.vertical) {
      const double x = px_x(pos);
      svg_ += "<line class=\"rule\" x1=\"" + px(x) + "\" y1=\"" + px(top_) + "\" x2=\"" + px(x) +
              "\" y2=\"" + px(bottom_) + "\"" + style + "/>\n";
      if (!r.label.empty()) {
        const bool flip = x + 4.0 + text_width_px(r.label, kFontPx) > right_;
        overlay_ += text_element(flip ? x - 4.0 : x + 4.0, top_ + kFontPx + 3.0, r.label,
                                 flip ? "end" : "start", label_style);
      }
    } else {
      const double y = px_y(pos);
      svg_ += "<line class=\"rule\" x1=\"" + px(left_) + "\" y1=\"" + px(y) + "\" x2=\"" +
              px(right_) + "\" y2=\"" + px(y) + "\"" + style + "/>\n";
      if (!r.label.empty()) {
        const bool below = y - 4.0 - kFontPx < top_;
        overlay_ += text_element(right_ - 4.0, below ? y + kFontPx + 2.0 : y - 4.0, r.label, "end",
                                 label_style);
      }
    }
  }

  void frame_and_ticks() {
    svg_ += "<rect class=\"frame\" x=\"" + px(left_) + "\" y=\"" + px(top_) + "\" width=\"" +
            px(layout_.plot_width_px) + "\" height=\"" + px(layout_.plot_height_px) +
            "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
    svg_ += "<g class=\"ticks\" stroke=\"#333333\" stroke-width=\"1\">\n";
    for (double t : layout_.x.ticks) {
      const std::string x = px(layout_.to_px_x(t));
      svg_ += "<line x1=\"" + x + "\" y1=\"" + px(bottom_) + "\" x2=\"" + x + "\" y2=\"" +
              px(bottom_ + kTickLengthPx) + "\"/>\n";
    }
    for (double t : layout_.y.ticks) {
      const std::string y = px(layout_.to_px_y(t));
      svg_ += "<line x1=\"" + px(left_ - kTickLengthPx) + "\" y1=\"" + y + "\" x2=\"" + px(left_) +
              "\" y2=\"" + y + "\"/>\n";
    }
    svg_ += "</g>\n<g class=\"tick-labels\" fill=\"#333333\">\n";
    for (std::size_t i = 0; i < layout_.x.ticks.size(); ++i) {
      svg_ += text_element(layout_.to_px_x(layout_.x.ticks[i]),
                           bottom_ + kTickLengthPx + 3.0 + kFontPx, layout_.x.labels[i], "middle");
    }
    for (std::size_t i = 0; i < layout_.y.ticks.size(); ++i) {
      svg_ += text_element(left_ - kTickLengthPx - 3.0, layout_.to_px_y(layout_.y.ticks[i]),
                           layout_.y.labels[i], "end", " dy=\"0.35em\"");
    }
    svg_ += "</g>\n";
  }

  // Axis labels and title.
  void labels() {
    if (!f_.x_label_.empty()) {
      svg_ += text_element(left_ + 0.5 * layout_.plot_width_px, height_px_ - 8.0, f_.x_label_,
                           "middle", " class=\"axis-label\" fill=\"#222222\"");
    }
    if (!f_.y_label_.empty()) {
      const double cx = 8.0 + kFontPx;
      const double cy = top_ + 0.5 * layout_.plot_height_px;
      svg_ += "<text class=\"axis-label\" transform=\"translate(" + px(cx) + "," + px(cy) +
              ") rotate(-90)\" x=\"0\" y=\"0\" text-anchor=\"middle\" fill=\"#222222\">" +
              xml_escape(f_.y_label_) + "</text>\n";
    }
    if (!f_.title_.empty()) {
      svg_ +=
          text_element(0.5 * width_px_, 22.0, f_.title_, "middle",
                       " class=\"title\" font-size=\"14\" font-weight=\"bold\" fill=\"#111111\"");
    }
  }

  // Reference line labels, text annotations and the "no data" note.
  void annotations() {
    svg_ += "<g class=\"annotations\">\n" + overlay_;
    for (const Element& element : f_.elements_) {
      const auto* t = std::get_if<Text>(&element);
      if (t == nullptr) continue;
      const UV at = to_uv(t->at.x, t->at.y);
      if (at.u < -1e-9L || at.u > 1.0L + 1e-9L || at.v < -1e-9L || at.v > 1.0L + 1e-9L) continue;
      svg_ += text_element(
          px_x(at.u) + t->style.dx_px, px_y(at.v) + t->style.dy_px, t->text,
          internal::anchor_name(t->style.anchor),
          attr("fill", t->style.color) + " font-size=\"" + num(t->style.size_px) + "\"");
    }
    if (f_.empty()) {
      svg_ += text_element(left_ + 0.5 * layout_.plot_width_px, top_ + 0.5 * layout_.plot_height_px,
                           "no data", "middle",
                           " class=\"no-data\" fill=\"#888888\" font-style=\"italic\"");
    }
    svg_ += "</g>\n";
  }

  // One legend row: a line swatch (series) or a filled box (band, polygon).
  struct Entry {
    std::string label;
    bool line = true;
    std::string color;
    double width = 1.5;
    bool dashed = false;
    bool markers = false;
    std::string fill;
    std::string stroke;
    double opacity = 1.0;
  };

  std::vector<Entry> legend_entries() const {
    std::vector<Entry> entries;
    for (const Element& element : f_.elements_) {
      if (const auto* s = std::get_if<Series>(&element); s && !s->label.empty()) {
        entries.push_back({s->label, true, s->color, s->width, s->dashed, s->markers, {}, {}, 1.0});
      } else if (const auto* b = std::get_if<Band>(&element); b && !b->label.empty()) {
        entries.push_back({b->label, false, {}, 1.0, false, false, b->color, "none", b->opacity});
      } else if (const auto* p = std::get_if<Polygon>(&element); p && !p->style.label.empty()) {
        entries.push_back({p->style.label,
                           false,
                           {},
                           p->style.stroke_width,
                           p->style.dashed,
                           false,
                           paint(p->style.fill),
                           paint(p->style.stroke),
                           p->style.opacity});
      }
    }
    return entries;
  }

  void legend() {
    const std::vector<Entry> entries = legend_entries();
    if (f_.legend_ == LegendPosition::kNone || entries.empty()) return;
    constexpr double kRow = 16.0;
    constexpr double kSwatch = 24.0;
    constexpr double kPad = 6.0;
    double widest = 0.0;
    for (const Entry& e : entries) widest = std::max(widest, text_width_px(e.label, kFontPx));
    const double box_w = kPad + kSwatch + kPad + widest + kPad;
    const double box_h = kPad + kRow * static_cast<double>(entries.size());
    const LegendPosition at = f_.legend_;
    const bool at_right = at == LegendPosition::kTopRight || at == LegendPosition::kBottomRight;
    const bool at_top = at == LegendPosition::kTopRight || at == LegendPosition::kTopLeft;
    const double bx = at_right ? right_ - 8.0 - box_w : left_ + 8.0;
    const double by = at_top ? top_ + 8.0 : bottom_ - 8.0 - box_h;
    svg_ += "<g class=\"legend\">\n<rect x=\"" + px(bx) + "\" y=\"" + px(by) + "\" width=\"" +
            px(box_w) + "\" height=\"" + px(box_h) +
            "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#cccccc\" stroke-width=\"1\"/>\n";
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Entry& e = entries[i];
      const double cy = by + kPad + kRow * (static_cast<double>(i) + 0.5) - 1.0;
      const double sx = bx + kPad;
      if (e.line) {
        svg_ += "<line x1=\"" + px(sx) + "\" y1=\"" + px(cy) + "\" x2=\"" + px(sx + kSwatch) +
                "\" y2=\"" + px(cy) + "\"" + attr("stroke", e.color) + " stroke-width=\"" +
                num(e.width) + "\"" +
                (e.dashed ? attr("stroke-dasharray", dash_array(e.width)) : "") + "/>\n";
        if (e.markers) {
          svg_ += "<circle cx=\"" + px(sx + 0.5 * kSwatch) + "\" cy=\"" + px(cy) + "\" r=\"" +
                  num(std::max(2.0, 1.6 * e.width)) + "\"" + attr("fill", e.color) + "/>\n";
        }
      } else {
        ShapeStyle st;
        st.fill = e.fill;
        st.stroke = e.stroke;
        st.opacity = e.opacity;
        st.stroke_width = e.width;
        st.dashed = e.dashed;
        svg_ += "<rect x=\"" + px(sx) + "\" y=\"" + px(cy - 5.0) + "\" width=\"" + px(kSwatch) +
                "\" height=\"10\"" + shape_paint(st) + "/>\n";
      }
      svg_ += text_element(sx + kSwatch + kPad, cy, e.label, "start",
                           " dy=\"0.35em\" fill=\"#222222\"");
    }
    svg_ += "</g>\n";
  }

  const Figure& f_;
  const int width_px_;
  const int height_px_;
  const PlotLayout layout_;
  const double left_;
  const double top_;
  const double right_;
  const double bottom_;
  const long double x_span_;
  const long double y_span_;
  std::string svg_;
  std::string overlay_;
};

std::string Figure::to_svg(int width_px, int height_px) const {
  return SvgRenderer(*this, width_px, height_px).render();
}

}  // namespace dtmpc::plot
