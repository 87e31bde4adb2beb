// Tests of the figure and table library (include/dtmpc/plot/). The
// SVG output is checked structurally with the small XML checker in
// xml_check.h, and pixel positions against Figure::layout().

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/plot/table.h"

#include "test_util/xml_check.h"
#include <stdlib.h>

namespace dtmpc::plot {
namespace {

using testing::parse_points;
using testing::parse_xml;
using testing::XmlElement;
using Points = std::vector<std::pair<double, double>>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// SVG coordinates are written with two decimals.
constexpr double kPxTol = 0.0051;

XmlElement parse_or_fail(const std::string& svg) {
  const auto r = parse_xml(svg);
  EXPECT_TRUE(r.ok) << r.error;
  return r.root;
}

Points points_of(const XmlElement& e) {
  Points pts;
  EXPECT_TRUE(parse_points(e.attr("points"), &pts)) << e.attr("points");
  return pts;
}

// Polylines of all series, in document order.
std::vector<Points> series_polylines(const XmlElement& root) {
  std::vector<Points> out;
  for (const XmlElement* g : root.find_all("g", "series")) {
    for (const XmlElement* p : g->find_all("polyline")) out.push_back(points_of(*p));
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// ---------------------------------------------------------------------------
// Ticks

TEST(NiceAxis, ZeroToNinePointEightGivesEvenTicksUpToTen) {
  const AxisScale a = nice_axis(0.0, 9.8);
  EXPECT_EQ(a.ticks, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(a.labels, (std::vector<std::string>{"0", "2", "4", "6", "8", "10"}));
  EXPECT_EQ(a.min, 0.0);
  EXPECT_EQ(a.max, 10.0);
  EXPECT_EQ(a.step, 2.0);
}

TEST(NiceAxis, EightToTenPointFourGivesHalfSteps) {
  const AxisScale a = nice_axis(8.0, 10.4);
  EXPECT_EQ(a.ticks, (std::vector<double>{8, 8.5, 9, 9.5, 10, 10.5}));
  EXPECT_EQ(a.labels, (std::vector<std::string>{"8.0", "8.5", "9.0", "9.5", "10.0", "10.5"}));
  EXPECT_EQ(a.min, 8.0);
  EXPECT_EQ(a.max, 10.5);
}

TEST(NiceAxis, DecimalTicksAreTheNearestDoubles) {
  // Accumulating 0.1 would give 0.30000000000000004; the ticks must be 0.3.
  const AxisScale a = nice_axis(0.0, 0.35);
  EXPECT_EQ(a.step, 0.1);
  ASSERT_EQ(a.ticks.size(), 5u);
  EXPECT_EQ(a.ticks[3], 0.3);
  EXPECT_EQ(a.labels[3], "0.3");
  const AxisScale b = nice_axis(0.0, 1.0);
  EXPECT_EQ(b.ticks, (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
}

TEST(NiceAxis, RangeOnTicksIsNotWidened) {
  const AxisScale a = nice_axis(0.0, 10.0);
  EXPECT_EQ(a.min, 0.0);
  EXPECT_EQ(a.max, 10.0);
  EXPECT_EQ(a.ticks.size(), 6u);
}

TEST(NiceAxis, RangeAcrossZeroHasAnExactZeroTick) {
  const AxisScale a = nice_axis(-3.2, 4.1);
  EXPECT_EQ(a.ticks, (std::vector<double>{-4, -2, 0, 2, 4, 6}));
  EXPECT_EQ(a.labels[2], "0");
  const AxisScale b = nice_axis(-0.25, 0.05);  // step 0.1, ticks -0.3 .. 0.1
  ASSERT_EQ(b.ticks.size(), 5u);
  EXPECT_EQ(b.ticks[3], 0.0);
  EXPECT_FALSE(std::signbit(b.ticks[3]));
  EXPECT_EQ(b.labels, (std::vector<std::string>{"-0.3", "-0.2", "-0.1", "0.0", "0.1"}));
}

TEST(NiceAxis, ReversedArgumentsGiveTheSameAxis) {
  const AxisScale a = nice_axis(10.4, 8.0);
  EXPECT_EQ(a.ticks, nice_axis(8.0, 10.4).ticks);
}

TEST(NiceAxis, DegenerateAndNonFiniteInputsAreWidened) {
  const AxisScale a = nice_axis(5.0, 5.0);
  EXPECT_LT(a.min, 5.0);
  EXPECT_GT(a.max, 5.0);
  EXPECT_GE(a.ticks.size(), 2u);
  const AxisScale z = nice_axis(0.0, 0.0);
  EXPECT_EQ(z.min, -1.0);
  EXPECT_EQ(z.max, 1.0);
  const AxisScale n = nice_axis(kNaN, 3.0);
  EXPECT_EQ(n.min, 0.0);
  EXPECT_EQ(n.max, 1.0);
  const AxisScale i = nice_axis(-kInf, kInf);
  EXPECT_EQ(i.min, 0.0);
  EXPECT_EQ(i.max, 1.0);
}

// Over many ranges: the ticks cover the data, are spaced by a 1/2/5 x 10^k
// step, and their number stays in [3, target + 1].
TEST(NiceAxis, PropertiesHoldOverManyRanges) {
  const std::vector<double> starts = {-1234.5, -7.3, -0.004, 0.0, 0.013, 1.0, 8.0, 99.9, 1e5};
  const std::vector<double> widths = {1e-3, 0.07, 0.9, 1.0, 2.4, 9.8, 13.0, 77.0, 1e4};
  for (int target : {4, 6, 8}) {
    for (double lo : starts) {
      for (double width : widths) {
        const double hi = lo + width;
        const AxisScale a = nice_axis(lo, hi, target);
        SCOPED_TRACE(::testing::Message() << "[" << lo << ", " << hi << "] target " << target);
        // The data is covered up to the 1e-9 step slack of the widening.
        EXPECT_LE(a.min, lo + 1e-9 * a.step);
        EXPECT_GE(a.max, hi - 1e-9 * a.step);
        EXPECT_EQ(a.ticks.front(), a.min);
        EXPECT_EQ(a.ticks.back(), a.max);
        EXPECT_GE(a.ticks.size(), 3u);
        EXPECT_LE(a.ticks.size(), static_cast<std::size_t>(target + 1));
        const double mantissa = a.step / std::pow(10.0, std::floor(std::log10(a.step)));
        EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                    std::abs(mantissa - 5) < 1e-9)
            << a.step;
        for (std::size_t k = 1; k < a.ticks.size(); ++k) {
          EXPECT_NEAR(a.ticks[k] - a.ticks[k - 1], a.step, 1e-9 * (std::abs(a.max) + a.step));
        }
        ASSERT_EQ(a.labels.size(), a.ticks.size());
        for (std::size_t k = 1; k < a.labels.size(); ++k) EXPECT_NE(a.labels[k], a.labels[k - 1]);
      }
    }
  }
}

TEST(NiceAxis, LargeAndTinyMagnitudesGetCompactDistinctLabels) {
  const AxisScale big = nice_axis(0.0, 3e7);
  EXPECT_EQ(big.labels, (std::vector<std::string>{"0", "1e7", "2e7", "3e7"}));
  const AxisScale big8 = nice_axis(0.0, 3e7, 8);
  EXPECT_EQ(big8.labels,
            (std::vector<std::string>{"0", "5e6", "1e7", "1.5e7", "2e7", "2.5e7", "3e7"}));
  const AxisScale tiny = nice_axis(1e-9, 3e-9);
  EXPECT_EQ(tiny.labels, (std::vector<std::string>{"1e-9", "1.5e-9", "2e-9", "2.5e-9", "3e-9"}));
}

TEST(NiceAxis, FixedAxisKeepsTheRangeAndTicksInside) {
  const AxisScale a = fixed_axis(0.3, 9.7);
  EXPECT_EQ(a.min, 0.3);
  EXPECT_EQ(a.max, 9.7);
  EXPECT_EQ(a.ticks, (std::vector<double>{2, 4, 6, 8}));
  // Of steps 10 (3 ticks inside) and 5 (6 ticks), 5 is closer to 5 targets.
  EXPECT_EQ(fixed_axis(-5.2, 23.1, 5).ticks, (std::vector<double>{-5, 0, 5, 10, 15, 20}));
  EXPECT_EQ(fixed_axis(23.1, -5.2, 5).min, -5.2);
  EXPECT_THROW(fixed_axis(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(fixed_axis(kNaN, 1.0), std::invalid_argument);
  EXPECT_THROW(fixed_axis(0.0, kInf), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Number formatting and escaping

TEST(NumberFormat, FormatNumber) {
  EXPECT_EQ(format_number(0.1 + 0.2, 6), "0.3");
  EXPECT_EQ(format_number(0.1 + 0.2, 17), "0.30000000000000004");
  EXPECT_EQ(format_number(-0.0, 3), "0");
  EXPECT_EQ(format_number(0.0, 3), "0");
  EXPECT_EQ(format_number(-1e-20, 3), "-1e-20");
  EXPECT_EQ(format_number(-0.00001234, 2), "-1.2e-5");
  EXPECT_EQ(format_number(0.000123, 3), "0.000123");
  EXPECT_EQ(format_number(123456.0, 3), "123000");
  EXPECT_EQ(format_number(1234567.0, 3), "1.23e6");
  EXPECT_EQ(format_number(9.9996, 4), "10");
  EXPECT_EQ(format_number(999999.6, 6), "1e6");
  EXPECT_EQ(format_number(-2.5, 3), "-2.5");
  EXPECT_EQ(format_number(100.0, 3), "100");
  EXPECT_EQ(format_number(1e21, 3), "1e21");
  EXPECT_EQ(format_number(1.23, 0), "1");  // significant clamped to 1
  EXPECT_EQ(format_number(kNaN, 3), "nan");
  EXPECT_EQ(format_number(kInf, 3), "inf");
  EXPECT_EQ(format_number(-kInf, 3), "-inf");
}

TEST(NumberFormat, FormatFixed) {
  EXPECT_EQ(format_fixed(3.14159, 2), "3.14");
  EXPECT_EQ(format_fixed(-2.0, 0), "-2");
  EXPECT_EQ(format_fixed(-0.001, 2), "0.00");
  EXPECT_EQ(format_fixed(-1e-7, 3), "0.000");
  EXPECT_EQ(format_fixed(-0.0, 1), "0.0");
  EXPECT_EQ(format_fixed(0.1 + 0.2, 3), "0.300");
  EXPECT_EQ(format_fixed(kNaN, 2), "nan");
}

TEST(NumberFormat, XmlEscape) {
  EXPECT_EQ(xml_escape("a & b < c > d \"e\" 'f'"),
            "a &amp; b &lt; c &gt; d &quot;e&quot; &apos;f&apos;");
  EXPECT_EQ(xml_escape("σ ± 2 m/s²"), "σ ± 2 m/s²");              // valid UTF-8 unchanged
  EXPECT_EQ(xml_escape("a\x01z"), "a\xEF\xBF\xBDz");              // control character
  EXPECT_EQ(xml_escape("tab\tnl\n"), "tab\tnl\n");                // allowed whitespace
  EXPECT_EQ(xml_escape("\xFF"), "\xEF\xBF\xBD");                  // not UTF-8
  EXPECT_EQ(xml_escape("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");  // overlong '/'
  EXPECT_EQ(xml_escape("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // surrogate
  EXPECT_EQ(xml_escape("\xE2\x82"), "\xEF\xBF\xBD\xEF\xBF\xBD");                  // truncated
}

TEST(NumberFormat, PaletteIsOkabeItoAndCycles) {
  EXPECT_EQ(palette_color(0), okabe_ito::kBlue);
  EXPECT_EQ(palette_color(1), okabe_ito::kVermillion);
  EXPECT_EQ(palette_color(kPaletteSize), palette_color(0));
  std::vector<std::string_view> all;
  for (std::size_t i = 0; i < kPaletteSize; ++i) all.push_back(palette_color(i));
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::unique(all.begin(), all.end()), all.end());
}

// ---------------------------------------------------------------------------
// SVG structure

TEST(SvgDocument, DocumentIsWellFormedAndTextIsEscaped) {
  Figure fig;
  fig.set_title("Speed & <distance>")
      .set_x_label("time", "s")
      .set_y_label("speed \"v\"", "m/s")
      .add_line({.label = "DT-MPC <σ> & co", .x = {0, 1, 2, 3, 4}, .y = {1, 2, 3, 2, 1}})
      .add_text(2, 3, "peak <here>");
  const std::string svg = fig.to_svg();
  const auto parsed = parse_xml(svg);
  ASSERT_TRUE(parsed.ok) << parsed.error;
  const XmlElement& root = parsed.root;

  EXPECT_EQ(svg.rfind("<?xml version=\"1.0\"", 0), 0u);
  EXPECT_EQ(root.name, "svg");
  EXPECT_EQ(root.attr("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(root.attr("viewBox"), "0 0 720 420");
  EXPECT_EQ(root.attr("width"), "720");
  EXPECT_EQ(root.attr("height"), "420");

  // Raw text never appears unescaped; the parsed text round-trips.
  EXPECT_EQ(svg.find("Speed & <"), std::string::npos);
  EXPECT_NE(svg.find("Speed &amp; &lt;distance&gt;"), std::string::npos);
  const auto titles = root.find_all("text", "title");
  ASSERT_EQ(titles.size(), 1u);
  EXPECT_EQ(titles[0]->text, "Speed & <distance>");
  const auto axis_labels = root.find_all("text", "axis-label");
  ASSERT_EQ(axis_labels.size(), 2u);
  EXPECT_EQ(axis_labels[0]->text, "time [s]");
  EXPECT_EQ(axis_labels[1]->text, "speed \"v\" [m/s]");
  const auto legends = root.find_all("g", "legend");
  ASSERT_EQ(legends.size(), 1u);
  EXPECT_NE(legends[0]->all_text().find("DT-MPC <σ> & co"), std::string::npos);
  EXPECT_NE(root.all_text().find("peak <here>"), std::string::npos);

  // White background covering the canvas.
  const auto bg = root.find_all("rect", "background");
  ASSERT_EQ(bg.size(), 1u);
  EXPECT_EQ(bg[0]->attr("fill"), "#ffffff");
  EXPECT_EQ(bg[0]->attr("width"), "720");

  // The data group is clipped to the frame.
  const auto clips = root.find_all("clipPath");
  ASSERT_EQ(clips.size(), 1u);
  const auto data = root.find_all("g", "data");
  ASSERT_EQ(data.size(), 1u);
  EXPECT_EQ(data[0]->attr("clip-path"), "url(#" + clips[0]->attr("id") + ")");
  const auto frame = root.find_all("rect", "frame");
  ASSERT_EQ(frame.size(), 1u);
  const XmlElement& clip_rect = clips[0]->children.at(0);
  for (const char* key : {"x", "y", "width", "height"}) {
    EXPECT_EQ(clip_rect.attr(key), frame[0]->attr(key)) << key;
  }

  // One tick label per tick.
  const PlotLayout L = fig.layout();
  const auto tick_groups = root.find_all("g", "tick-labels");
  ASSERT_EQ(tick_groups.size(), 1u);
  EXPECT_EQ(tick_groups[0]->find_all("text").size(), L.x.ticks.size() + L.y.ticks.size());
  std::vector<std::string> texts;
  for (const XmlElement* t : tick_groups[0]->find_all("text")) texts.push_back(t->text);
  for (const std::string& label : L.x.labels) {
    EXPECT_NE(std::find(texts.begin(), texts.end(), label), texts.end()) << label;
  }
}

TEST(SvgDocument, CheckerRejectsMalformedDocuments) {
  // The checker itself must be able to fail.
  EXPECT_FALSE(parse_xml("<svg><g></svg>").ok);
  EXPECT_FALSE(parse_xml("<svg><text>a & b</text></svg>").ok);
  EXPECT_FALSE(parse_xml("<svg><text>a < b</text></svg>").ok);
  EXPECT_FALSE(parse_xml("<svg a=\"1\" a=\"2\"/>").ok);
  EXPECT_FALSE(parse_xml("<svg a=1/>").ok);
  EXPECT_FALSE(parse_xml("<svg/><svg/>").ok);
  EXPECT_FALSE(parse_xml("<svg><text>&nbsp;</text></svg>").ok);
  EXPECT_TRUE(parse_xml("<?xml version=\"1.0\"?>\n<svg a='&lt;'><t>x &amp; y</t></svg>\n").ok);
}

TEST(SvgDocument, PolylineHasOnePointPerSampleAtTheMappedPixels) {
  const std::vector<double> x = {0, 1, 2, 3, 4};
  const std::vector<double> y = {0, 1, 4, 9, 16};
  Figure fig;
  fig.add_line({.label = "y = x^2", .x = x, .y = y});
  for (auto [w, h] : {std::pair{720, 420}, std::pair{300, 200}}) {
    const PlotLayout L = fig.layout(w, h);
    const auto lines = series_polylines(parse_or_fail(fig.to_svg(w, h)));
    ASSERT_EQ(lines.size(), 1u);
    ASSERT_EQ(lines[0].size(), x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(lines[0][i].first, L.to_px_x(x[i]), kPxTol) << i;
      EXPECT_NEAR(lines[0][i].second, L.to_px_y(y[i]), kPxTol) << i;
    }
    // The automatic ranges are nice and contain the data.
    EXPECT_EQ(L.x.min, 0.0);
    EXPECT_EQ(L.y.min, 0.0);
    EXPECT_GE(L.x.max, 4.0);
    EXPECT_GE(L.y.max, 16.0);
    EXPECT_EQ(L.y.max, L.y.ticks.back());
  }
}

TEST(SvgDocument, SeriesWithoutColourGetThePalette) {
  Figure fig;
  fig.add_line({.x = {0, 1}, .y = {0, 1}}).add_line({.x = {0, 1}, .y = {1, 0}});
  fig.add_line({.x = {0, 1}, .y = {1, 1}, .color = "#123456"});
  const XmlElement root = parse_or_fail(fig.to_svg());
  const auto polylines = root.find_all("polyline");
  ASSERT_EQ(polylines.size(), 3u);
  EXPECT_EQ(polylines[0]->attr("stroke"), palette_color(0));
  EXPECT_EQ(polylines[1]->attr("stroke"), palette_color(1));
  EXPECT_EQ(polylines[2]->attr("stroke"), "#123456");
  EXPECT_TRUE(root.find_all("g", "legend").empty());  // no labels, no legend
}

TEST(SvgDocument, DashesMarkersBandsAndRules) {
  Figure fig;
  fig.add_band({.label = "±2σ", .x = {0, 1, 2, 3}, .lower = {0, 0, 0, 0}, .upper = {1, 2, 2, 1}});
  fig.add_line(
      {.label = "mean", .x = {0, 1, 2, 3}, .y = {0.5, 1, 1, 0.5}, .dashed = true, .markers = true});
  fig.add_vertical_line(0.3, "phantom cleared");
  fig.add_horizontal_line(1.5, "limit");
  fig.add_vertical_line(99.0, "off the axes");  // widens the automatic x range
  fig.set_x_range(0, 3);                        // ... unless it is fixed
  const PlotLayout L = fig.layout();
  const XmlElement root = parse_or_fail(fig.to_svg());

  const auto bands = root.find_all("g", "band");
  ASSERT_EQ(bands.size(), 1u);
  const auto band_polys = bands[0]->find_all("polygon");
  ASSERT_EQ(band_polys.size(), 1u);
  EXPECT_EQ(points_of(*band_polys[0]).size(), 8u);  // upper forward, lower back

  const auto series = root.find_all("g", "series");
  ASSERT_EQ(series.size(), 1u);
  const auto polyline = series[0]->find_all("polyline");
  ASSERT_EQ(polyline.size(), 1u);
  EXPECT_FALSE(polyline[0]->attr("stroke-dasharray").empty());
  const auto markers = series[0]->find_all("g", "markers");
  ASSERT_EQ(markers.size(), 1u);
  EXPECT_EQ(markers[0]->find_all("circle").size(), 4u);

  const auto rules = root.find_all("line", "rule");
  ASSERT_EQ(rules.size(), 2u);  // the one at x = 99 is outside [0, 3]
  EXPECT_NEAR(std::stod(rules[0]->attr("x1")), L.to_px_x(0.3), kPxTol);
  EXPECT_NEAR(std::stod(rules[0]->attr("y1")), L.plot_top_px, kPxTol);
  EXPECT_NEAR(std::stod(rules[0]->attr("y2")), L.plot_top_px + L.plot_height_px, kPxTol);
  EXPECT_NEAR(std::stod(rules[1]->attr("y1")), L.to_px_y(1.5), kPxTol);
  const std::string text = root.all_text();
  EXPECT_NE(text.find("phantom cleared"), std::string::npos);
  EXPECT_NE(text.find("limit"), std::string::npos);
  EXPECT_EQ(text.find("off the axes"), std::string::npos);

  // Legend: the band and the line, in insertion order.
  const auto legend = root.find_all("g", "legend");
  ASSERT_EQ(legend.size(), 1u);
  const auto entries = legend[0]->find_all("text");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0]->text, "±2σ");
  EXPECT_EQ(entries[1]->text, "mean");
}

TEST(SvgDocument, DataOutsideFixedRangesIsClippedAndBounded) {
  Figure fig;
  fig.set_x_range(0, 10).set_y_range(-1, 1);
  fig.add_line({.x = {-50, 0, 5, 10, 1e12}, .y = {0, 1e300, -1e300, 0.5, 0.5}});
  fig.add_polygon({{-1e200, -1e200}, {1e200, -1e200}, {0, 1e200}});
  const std::string svg = fig.to_svg();
  const XmlElement root = parse_or_fail(svg);
  const PlotLayout L = fig.layout();
  EXPECT_EQ(L.x.min, 0.0);
  EXPECT_EQ(L.x.max, 10.0);
  EXPECT_EQ(L.y.min, -1.0);
  EXPECT_EQ(svg.find("e+"), std::string::npos);
  int coordinates = 0;
  for (const char* element : {"polyline", "polygon"}) {
    for (const XmlElement* e : root.find_all(element)) {
      for (const auto& [px, py] : points_of(*e)) {
        ++coordinates;
        EXPECT_LT(std::abs(px), 10 * 720.0);
        EXPECT_LT(std::abs(py), 10 * 420.0);
      }
    }
  }
  EXPECT_GT(coordinates, 3);
}

TEST(SvgDocument, EllipseIsTrueInDataCoordinatesWithoutEqualAspect) {
  Figure fig;  // x spans 0..100, y spans 0..10: very different scales
  fig.set_x_range(0, 100).set_y_range(0, 10);
  const double cx = 50, cy = 5, a = 20, b = 2, heading = 0.1;
  fig.add_ellipse(cx, cy, a, b, heading, {.fill = "#cccccc"});
  const PlotLayout L = fig.layout();
  const XmlElement root = parse_or_fail(fig.to_svg());
  const auto polys = root.find_all("polygon");
  ASSERT_EQ(polys.size(), 1u);
  const Points pts = points_of(*polys[0]);
  EXPECT_EQ(pts.size(), 96u);
  for (const auto& [px, py] : pts) {
    const double x = L.x.min + (px - L.plot_left_px) / L.x_scale() - cx;
    const double y = L.y.min + (L.plot_top_px + L.plot_height_px - py) / L.y_scale() - cy;
    const double along = std::cos(heading) * x + std::sin(heading) * y;
    const double across = -std::sin(heading) * x + std::cos(heading) * y;
    EXPECT_NEAR(std::hypot(along / a, across / b), 1.0, 0.01);
  }
}

TEST(SvgDocument, DeterministicAndSizeChecked) {
  Figure fig;
  fig.add_line({.label = "a", .x = {0, 1, 2}, .y = {3, 1, 2}});
  EXPECT_EQ(fig.to_svg(), fig.to_svg());
  EXPECT_THROW(fig.to_svg(100, 420), std::invalid_argument);
  EXPECT_THROW(fig.to_svg(720, 50), std::invalid_argument);
  EXPECT_THROW(fig.add_line({.x = {0, 1}, .y = {0}}), std::invalid_argument);
  EXPECT_THROW(fig.add_band({.x = {0, 1}, .lower = {0, 1}, .upper = {1}}), std::invalid_argument);
  EXPECT_THROW(fig.add_polygon({{0, 0}, {1, 0}, {0, 1}}, {.opacity = 1.5}), std::invalid_argument);
  EXPECT_THROW(fig.add_ellipse(0, 0, -1, 1, 0), std::invalid_argument);
  // Style numbers would be written into the SVG: non-finite ones are refused.
  EXPECT_THROW(fig.add_circle(0, 0, 1, {.stroke_width = kNaN}), std::invalid_argument);
  EXPECT_THROW(fig.add_line({.x = {0}, .y = {0}, .width = kInf}), std::invalid_argument);
  EXPECT_THROW(fig.add_vertical_line(1, "", {.width = kNaN}), std::invalid_argument);
  EXPECT_THROW(fig.add_text(0, 0, "a", {.size_px = 0}), std::invalid_argument);
  EXPECT_THROW(fig.add_text(0, 0, "a", {.dx_px = kNaN}), std::invalid_argument);
  EXPECT_THROW(fig.set_x_range(2, 1), std::invalid_argument);
  EXPECT_THROW(fig.set_id_prefix("1abc"), std::invalid_argument);
  fig.set_id_prefix("speed-fig");
  EXPECT_NE(fig.to_svg().find("url(#speed-fig-clip)"), std::string::npos);
}

TEST(SvgDocument, LongTickLabelsDoNotOverlap) {
  Figure fig;
  fig.add_line({.x = {123456.125, 123456.875}, .y = {0, 1}});
  const PlotLayout L = fig.layout(240, 200);
  double widest = 0;
  for (const std::string& l : L.x.labels) widest = std::max(widest, 0.62 * 11 * l.size());
  EXPECT_GE(L.x.step * L.x_scale(), widest);
}

// ---------------------------------------------------------------------------
// Equal aspect

struct MapCase {
  double x0, x1, y0, y1;
  int w, h;
};

TEST(EqualAspect, OneMetreInXEqualsOneMetreInY) {
  for (const MapCase& c : {MapCase{0, 100, 0, 10, 720, 420}, MapCase{0, 10, 0, 100, 720, 420},
                           MapCase{-35, 35, 5, 60, 400, 400}, MapCase{0, 50, 0, 50, 900, 300}}) {
    SCOPED_TRACE(::testing::Message() << c.x1 << " x " << c.y1 << " at " << c.w << "x" << c.h);
    Figure fig;
    fig.set_equal_aspect(true).set_x_label("x", "m").set_y_label("y", "m");
    fig.add_line({.x = {c.x0, c.x1}, .y = {c.y0, c.y1}});
    // A 10 m x 10 m building at the data's lower-left corner.
    fig.add_polygon({{c.x0, c.y0}, {c.x0 + 10, c.y0}, {c.x0 + 10, c.y0 + 10}, {c.x0, c.y0 + 10}});
    const PlotLayout L = fig.layout(c.w, c.h);
    EXPECT_NEAR(L.x_scale() / L.y_scale(), 1.0, 1e-9);
    EXPECT_LE(L.x.min, c.x0);
    EXPECT_GE(L.x.max, c.x1);
    EXPECT_LE(L.y.min, c.y0);
    EXPECT_GE(L.y.max, c.y1);

    const XmlElement root = parse_or_fail(fig.to_svg(c.w, c.h));
    const auto polys = root.find_all("polygon");
    ASSERT_EQ(polys.size(), 1u);
    const Points sq = points_of(*polys[0]);
    ASSERT_EQ(sq.size(), 4u);
    const double width_px = sq[1].first - sq[0].first;
    const double height_px = sq[1].second - sq[2].second;  // pixel y grows downwards
    EXPECT_GT(width_px, 1.0);
    EXPECT_NEAR(width_px, height_px, 2 * kPxTol);
  }
}

TEST(EqualAspect, WithoutItTheSameMapIsDistorted) {
  Figure fig;
  fig.add_line({.x = {0, 100}, .y = {0, 10}});
  const PlotLayout L = fig.layout();
  EXPECT_GT(std::abs(L.x_scale() / L.y_scale() - 1.0), 0.5);
}

TEST(EqualAspect, FixedRangesStayVisible) {
  Figure fig;
  fig.set_equal_aspect(true).set_x_range(-5, 5).set_y_range(0, 100);
  const PlotLayout L = fig.layout();
  EXPECT_NEAR(L.x_scale() / L.y_scale(), 1.0, 1e-9);
  EXPECT_LE(L.x.min, -5.0);
  EXPECT_GE(L.x.max, 5.0);
  EXPECT_EQ(L.y.min, 0.0);
  EXPECT_EQ(L.y.max, 100.0);
  EXPECT_NEAR(L.x.min + L.x.max, 0.0, 1e-9);  // widened about the centre
  parse_or_fail(fig.to_svg());
  const double r = 5.0;
  Figure circle_fig;
  circle_fig.set_equal_aspect(true).add_circle(0, 0, r).add_line({.x = {-40, 40}, .y = {-3, 3}});
  const PlotLayout C = circle_fig.layout();
  const XmlElement circle_root = parse_or_fail(circle_fig.to_svg());
  const auto polys = circle_root.find_all("polygon");
  ASSERT_EQ(polys.size(), 1u);
  for (const auto& [px, py] : points_of(*polys[0])) {
    EXPECT_NEAR(std::hypot(px - C.to_px_x(0), py - C.to_px_y(0)), r * C.x_scale(), 2 * kPxTol);
  }
}

// ---------------------------------------------------------------------------
// Non-finite data and empty figures

TEST(NonFiniteData, PointsAreDroppedAndSplitTheLine) {
  Figure fig;
  fig.add_line({.label = "v",
                .x = {0, 1, 2, 3, 4, 5, 6, 7, 8},
                .y = {0, 1, kNaN, 3, 4, kInf, 6, 7, -kInf},
                .markers = true});
  const std::string svg = fig.to_svg();
  const XmlElement root = parse_or_fail(svg);
  const auto lines = series_polylines(root);
  ASSERT_EQ(lines.size(), 3u);
  const PlotLayout L = fig.layout();
  const std::vector<std::vector<double>> expected_x = {{0, 1}, {3, 4}, {6, 7}};
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(lines[k].size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(lines[k][i].first, L.to_px_x(expected_x[k][i]), kPxTol);
    }
  }
  EXPECT_EQ(root.find_all("g", "markers").at(0)->find_all("circle").size(), 6u);
  // Automatic ranges ignore the non-finite values.
  EXPECT_EQ(L.y.min, 0.0);
  EXPECT_GE(L.y.max, 7.0);
  EXPECT_LE(L.y.max, 10.0);
  const std::string text = lower(svg);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST(NonFiniteData, NonFiniteXAndIsolatedPoints) {
  Figure fig;
  fig.add_line({.x = {0, kNaN, 2, 3, kNaN, 5, 6}, .y = {0, 1, 2, kNaN, 4, 5, 6}});
  const XmlElement root = parse_or_fail(fig.to_svg());
  const auto lines = series_polylines(root);
  ASSERT_EQ(lines.size(), 1u);  // 5-6; the isolated 0 and 2 become dots
  EXPECT_EQ(lines[0].size(), 2u);
  EXPECT_EQ(root.find_all("g", "series").at(0)->find_all("circle").size(), 2u);
}

TEST(NonFiniteData, BandsSplitAndPolygonsDropVertices) {
  Figure fig;
  fig.add_band(
      {.x = {0, 1, 2, 3, 4, 5}, .lower = {0, 0, kNaN, 0, 0, 0}, .upper = {1, 1, 1, 1, 1, kInf}});
  fig.add_polygon({{0, 0}, {kNaN, 1}, {2, 0}, {1, 2}});
  const std::string svg = fig.to_svg();
  const XmlElement root = parse_or_fail(svg);
  const auto band = root.find_all("g", "band");
  ASSERT_EQ(band.size(), 1u);
  const auto parts = band[0]->find_all("polygon");
  ASSERT_EQ(parts.size(), 2u);  // x 0..1 and x 3..4
  EXPECT_EQ(points_of(*parts[0]).size(), 4u);
  EXPECT_EQ(points_of(*parts[1]).size(), 4u);
  const auto all = root.find_all("polygon");
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(points_of(*all[2]).size(), 3u);
  EXPECT_EQ(lower(svg).find("nan"), std::string::npos);
}

TEST(NonFiniteData, AllNonFiniteDataRendersAsEmpty) {
  Figure fig;
  fig.add_line({.label = "diverged", .x = {0, 1, 2}, .y = {kNaN, kInf, kNaN}});
  EXPECT_TRUE(fig.empty());
  const XmlElement root = parse_or_fail(fig.to_svg());
  EXPECT_EQ(root.find_all("text", "no-data").size(), 1u);
  EXPECT_TRUE(root.find_all("polyline").empty());
}

TEST(EmptyFigure, EmptyFigureStillHasAxesAndANote) {
  Figure fig;
  fig.set_title("Nothing yet").set_x_label("t", "s").set_y_label("v", "m/s");
  fig.add_vertical_line(0.3, "phantom cleared");  // reference lines are not data
  EXPECT_TRUE(fig.empty());
  const XmlElement root = parse_or_fail(fig.to_svg());
  const auto note = root.find_all("text", "no-data");
  ASSERT_EQ(note.size(), 1u);
  EXPECT_EQ(note[0]->text, "no data");
  EXPECT_EQ(root.find_all("rect", "frame").size(), 1u);
  EXPECT_GE(root.find_all("g", "tick-labels").at(0)->find_all("text").size(), 4u);
  EXPECT_GE(root.find_all("g", "grid").at(0)->find_all("line").size(), 4u);

  Figure with_data;
  with_data.add_line({.x = {0, 1}, .y = {0, 1}});
  EXPECT_FALSE(with_data.empty());
  EXPECT_TRUE(parse_or_fail(with_data.to_svg()).find_all("text", "no-data").empty());
}

// ---------------------------------------------------------------------------
// Atomic writes

class WriteSvgAtomically : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (std::filesystem::path(::testing::TempDir()) / "svg_plot_XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string read(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::filesystem::path dir_;
};

TEST_F(WriteSvgAtomically, MissingDirectoryThrowsNamingThePathAndLeavesNothing) {
  const std::string path = (dir_ / "missing" / "fig.svg").string();
  try {
    write_svg_atomically(path, "<svg/>");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "missing"));
  EXPECT_TRUE(listing().empty());
}

TEST_F(WriteSvgAtomically, ReplacesContentsAndLeavesNoTemporaryFile) {
  const std::filesystem::path path = dir_ / "fig.svg";
  write_svg_atomically(path.string(), "old contents, rather longer than the new ones");
  EXPECT_EQ(read(path), "old contents, rather longer than the new ones");
  const std::string svg = Figure().to_svg();
  write_svg_atomically(path.string(), svg);
  EXPECT_EQ(read(path), svg);
  EXPECT_EQ(listing(), (std::vector<std::string>{"fig.svg"}));
}

TEST_F(WriteSvgAtomically, FailedRenameRemovesTheTemporaryFile) {
  const std::filesystem::path path = dir_ / "fig.svg";
  std::filesystem::create_directory(path);  // rename(file, directory) fails
  std::filesystem::create_directory(path / "keep");
  EXPECT_THROW(write_svg_atomically(path.string(), "<svg/>"), std::runtime_error);
  EXPECT_EQ(listing(), (std::vector<std::string>{"fig.svg"}));
  EXPECT_TRUE(std::filesystem::is_directory(path / "keep"));
  EXPECT_THROW(write_svg_atomically("", "<svg/>"), std::runtime_error);
  EXPECT_THROW(write_svg_atomically((dir_ / "").string(), "<svg/>"), std::runtime_error);
}

// ---------------------------------------------------------------------------
// Tables

TEST(MarkdownTable, MarkdownWithRightAlignedNumbers) {
  Table t({"Planner", "Mean speed [m/s]", "Collisions", "Note"});
  t.add_row({"DT-MPC", "8.42", "0", "a|b"});
  t.add_row({"Conventional", "7.9", "2", ""});
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.columns(), 4u);
  EXPECT_EQ(t.to_markdown(),
            "| Planner      | Mean speed [m/s] | Collisions | Note |\n"
            "| :----------- | ---------------: | ---------: | :--- |\n"
            "| DT-MPC       |             8.42 |          0 | a\\|b |\n"
            "| Conventional |              7.9 |          2 |      |\n");
}

TEST(MarkdownTable, NumericDetectionAndExplicitAlignment) {
  Table t({"σ_v", "Δ", "rate", "x"});
  t.add_row({"1.2 ± 0.3", "—", "12.5 %", "1e-3"});
  t.add_row({"-4", "n/a", "7%", "ten"});
  t.add_row({"+.5", "", "100", "2"});
  t.set_align(0, Table::Align::kCenter);
  EXPECT_EQ(t.to_markdown(),
            "|    σ_v    | Δ   |   rate | x    |\n"
            "| :-------: | :-- | -----: | :--- |\n"
            "| 1.2 ± 0.3 | —   | 12.5 % | 1e-3 |\n"
            "|    -4     | n/a |     7% | ten  |\n"
            "|    +.5    |     |    100 | 2    |\n");
  EXPECT_THROW(t.add_row({"1", "2"}), std::invalid_argument);
  EXPECT_THROW(t.set_align(4, Table::Align::kLeft), std::out_of_range);
  EXPECT_THROW(Table(std::vector<std::string>{}), std::invalid_argument);
}

TEST(MarkdownTable, CellLineBreaksBecomeSpaces) {
  Table t({"a"});
  t.add_row({"two\nlines"});
  EXPECT_EQ(t.to_markdown(), "| a         |\n| :-------- |\n| two lines |\n");
}

}  // namespace
}  // namespace dtmpc::plot
