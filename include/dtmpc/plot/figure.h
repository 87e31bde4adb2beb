#pragma once
// Figures for `dtmpc report` (docs/results.md): a small, dependency-free SVG
// plotting library (colours: palette.h, numbers and escaping: format.h, axes:
// axis.h; Markdown tables: table.h).
//
// A Figure collects data elements in data coordinates (units are whatever the
// axis labels say: s, m, m/s, ...) and renders them with to_svg() into one
// complete, standalone SVG 1.1 document:
//   * valid XML: every piece of user text (title, labels, legend, annotations,
//     colours) is escaped; control characters and invalid UTF-8 are replaced,
//   * a viewBox and explicit width/height, a white background, a frame, a grid,
//     ticks with labels, axis labels with units, an optional title and legend,
//   * data is drawn inside a clip path, so anything outside the axes' ranges is
//     cut at the frame (and geometry far outside is clipped numerically, so no
//     huge coordinates are written),
//   * non-finite values (NaN, +-inf) are never written: a line breaks at them,
//     a band breaks at them, polygon vertices with them are dropped,
//   * output is deterministic (same figure, same bytes) and independent of the
//     C locale (numbers always use '.').
//
// Drawing order is: background, grid, data elements in insertion order (so add
// bands before the lines they surround, buildings before trajectories), frame,
// ticks, labels, text annotations, legend, title.
//
// Axis ranges: fixed when set with set_x_range()/set_y_range(); otherwise the
// data extent widened to "nice" tick bounds (steps 1, 2 or 5 x 10^k, see
// nice_axis()). With set_equal_aspect(true) one unit in x covers as many pixels
// as one unit in y (maps in metres are not distorted): automatic ranges are
// then the data extent plus 3 % on each side (a tight fit, ticks nice but
// inside), and the axis that would be drawn at the larger scale is widened
// symmetrically about its centre, so every requested or automatic range stays
// visible.
//
// Example:
//   Figure fig;
//   fig.set_title("Ego speed").set_x_label("time", "s").set_y_label("speed", "m/s");
//   fig.add_band({.label = "±2σ", .x = t, .lower = lo, .upper = hi, .color = "#0072B2"});
//   fig.add_line({.label = "DT-MPC", .x = t, .y = v});
//   fig.add_vertical_line(0.3, "phantom cleared");
//   write_svg_atomically("docs/figures/speed.svg", fig.to_svg());

#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "dtmpc/plot/axis.h"
#include "dtmpc/plot/palette.h"

namespace dtmpc::plot {

/// A point in data coordinates.
struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// Pixel geometry of one rendered figure, as computed by Figure::layout().
/// Pixel y grows downwards (SVG convention).
struct PlotLayout {
  int width_px = 0;
  int height_px = 0;
  double plot_left_px = 0.0;  ///< left edge of the axes' frame
  double plot_top_px = 0.0;   ///< top edge of the axes' frame
  double plot_width_px = 0.0;
  double plot_height_px = 0.0;
  AxisScale x;
  AxisScale y;

  /// Pixels per data unit along x and along y (equal with equal aspect).
  double x_scale() const { return plot_width_px / (x.max - x.min); }
  double y_scale() const { return plot_height_px / (y.max - y.min); }
  /// Data -> pixel mapping (before the 0.01 px rounding of the SVG text).
  double to_px_x(double x_data) const { return plot_left_px + (x_data - x.min) * x_scale(); }
  double to_px_y(double y_data) const {
    return plot_top_px + plot_height_px - (y_data - y.min) * y_scale();
  }
};

// ---------------------------------------------------------------------------
// Figure elements

/// A line through the points (x[i], y[i]) in order. Points with a non-finite
/// coordinate are skipped and break the line into separate polylines; an
/// isolated finite point between two breaks is drawn as a dot.
struct Series {
  std::string label{};  ///< legend text; empty: not in the legend
  std::vector<double> x{};
  std::vector<double> y{};  ///< same length as x
  std::string color{};      ///< SVG colour; empty: the next palette_color()
  double width = 1.5;       ///< stroke width [px]
  bool dashed = false;
  bool markers = false;  ///< a dot at every finite point
};

/// A filled area between lower[i] and upper[i] over x[i] (e.g. a +-2 sigma
/// band). Points where x, lower or upper is non-finite are skipped and split
/// the band.
struct Band {
  std::string label{};  ///< legend text; empty: not in the legend
  std::vector<double> x{};
  std::vector<double> lower{};  ///< same length as x
  std::vector<double> upper{};  ///< same length as x
  std::string color{};          ///< fill colour; empty: the next palette_color()
  double opacity = 0.2;         ///< fill opacity in [0, 1]
};

/// Fill and outline of a polygon, ellipse or circle.
struct ShapeStyle {
  std::string fill = "#BBBBBB";    ///< SVG colour; empty or "none": no fill
  std::string stroke = "#555555";  ///< SVG colour; empty or "none": no outline
  double opacity = 1.0;            ///< fill opacity in [0, 1]; the outline stays opaque
  double stroke_width = 1.0;       ///< [px]
  bool dashed = false;             ///< dashed outline
  std::string label{};             ///< legend text; empty: not in the legend
};

/// A vertical or horizontal reference line across the whole axes.
struct RuleStyle {
  std::string color = "#444444";
  double width = 1.0;  ///< [px]
  bool dashed = true;
};

enum class TextAnchor { kStart, kMiddle, kEnd };

/// A text annotation anchored at a data point, offset in pixels.
struct TextStyle {
  std::string color = "#222222";
  double size_px = 11.0;
  TextAnchor anchor = TextAnchor::kStart;
  double dx_px = 0.0;  ///< offset to the right
  double dy_px = 0.0;  ///< offset downwards
};

enum class LegendPosition { kNone, kTopRight, kTopLeft, kBottomRight, kBottomLeft };

// ---------------------------------------------------------------------------
// Figure

class Figure {
 public:
  Figure() = default;

  /// Title above the axes; empty: none.
  Figure& set_title(std::string title);
  /// Axis label drawn as "label [unit]" (just "label" if unit is empty).
  Figure& set_x_label(std::string label, std::string unit = {});
  Figure& set_y_label(std::string label, std::string unit = {});
  /// Fixes an axis range. Throws std::invalid_argument unless min < max and
  /// both are finite.
  Figure& set_x_range(double min, double max);
  Figure& set_y_range(double min, double max);
  /// One data unit in x spans as many pixels as one in y (for maps).
  Figure& set_equal_aspect(bool equal);
  Figure& set_legend(LegendPosition position);
  Figure& set_grid(bool grid);
  /// Prefix of the ids inside the document (the clip path), default
  /// "dtmpc-fig". Set distinct prefixes when inlining several figures into one
  /// HTML page; must be a valid XML name (letters, digits, '-', '_', '.', not
  /// starting with a digit, '-' or '.'), else std::invalid_argument.
  Figure& set_id_prefix(std::string prefix);

  /// Adds a line. Throws std::invalid_argument if x and y differ in length or
  /// width is not positive and finite.
  Figure& add_line(Series series);
  /// Adds a band. Throws std::invalid_argument if x, lower and upper differ in
  /// length or opacity is outside [0, 1].
  Figure& add_band(Band band);
  /// Adds a closed polygon (building footprint, obstacle). Vertices with a
  /// non-finite coordinate are dropped; with fewer than three left nothing is
  /// drawn. Throws std::invalid_argument for an opacity outside [0, 1] or a
  /// negative or non-finite stroke width.
  Figure& add_polygon(std::vector<Point> vertices, ShapeStyle style = {});
  /// Adds an ellipse centred at (cx, cy) with semi-axes `semi_major` along
  /// `heading` [rad, counter-clockwise from +x] and `semi_minor` across it, in
  /// data units (the convention of dtmpc::EllipseObstacle). It is drawn as a
  /// 96-gon through the data->pixel mapping, so it is correct with or without
  /// equal aspect. Throws std::invalid_argument for negative or non-finite
  /// semi-axes and for a style add_polygon() rejects; a non-finite centre or
  /// heading draws nothing.
  Figure& add_ellipse(double cx, double cy, double semi_major, double semi_minor, double heading,
                      ShapeStyle style = {});
  /// add_ellipse(cx, cy, radius, radius, 0, style).
  Figure& add_circle(double cx, double cy, double radius, ShapeStyle style = {});
  /// A reference line x = `x` (e.g. t = 0.3 s "phantom cleared"), its label
  /// written beside its top end. Non-finite x draws nothing; a width that is
  /// not positive and finite throws std::invalid_argument.
  Figure& add_vertical_line(double x, std::string label = {}, RuleStyle style = {});
  /// A reference line y = `y` (e.g. s = merge point), its label written above
  /// its right end. Non-finite y draws nothing; a width that is not positive
  /// and finite throws std::invalid_argument.
  Figure& add_horizontal_line(double y, std::string label = {}, RuleStyle style = {});
  /// A text annotation at (x, y). Drawn above the data and not clipped, but
  /// omitted when the anchor lies outside the axes (or is non-finite); does
  /// not widen automatic ranges. Throws std::invalid_argument unless size_px
  /// is positive and finite and the offsets are finite.
  Figure& add_text(double x, double y, std::string text, TextStyle style = {});

  /// True when no element has anything drawable (lines without a finite
  /// point, bands without a valid point, degenerate polygons, ...); reference
  /// lines and text do not count. An empty figure renders axes over [0, 1]
  /// (or the fixed ranges) with a "no data" note.
  bool empty() const;

  /// Pixel geometry and axis ranges the figure would be rendered with.
  /// Throws std::invalid_argument for a size below 160 x 120 px.
  PlotLayout layout(int width_px = 720, int height_px = 420) const;

  /// The complete standalone SVG document (UTF-8, starting with the XML
  /// declaration). Throws std::invalid_argument for a size below 160 x 120 px.
  std::string to_svg(int width_px = 720, int height_px = 420) const;

 private:
  class SvgRenderer;  // figure_svg.cc: to_svg()

  struct Polygon {
    std::vector<Point> vertices;
    ShapeStyle style;
  };
  struct Rule {
    bool vertical = true;
    double value = 0.0;
    std::string label;
    RuleStyle style;
  };
  struct Text {
    Point at;
    std::string text;
    TextStyle style;
  };
  using Element = std::variant<Series, Band, Polygon, Rule, Text>;

  std::string title_;
  std::string x_label_;
  std::string y_label_;
  bool has_x_range_ = false;
  bool has_y_range_ = false;
  double x_min_ = 0.0;
  double x_max_ = 1.0;
  double y_min_ = 0.0;
  double y_max_ = 1.0;
  bool equal_aspect_ = false;
  bool grid_ = true;
  LegendPosition legend_ = LegendPosition::kTopRight;
  std::string id_prefix_ = "dtmpc-fig";
  std::vector<Element> elements_;
  std::size_t auto_colors_ = 0;  ///< palette entries handed out so far
};

// ---------------------------------------------------------------------------
// Files

/// Writes `svg` (any text) to `path` atomically: the bytes go to a new
/// temporary file in the same directory (named "<file>.tmp.<pid>.<n>", created
/// exclusively with mode 0666 & ~umask), which is flushed to disk and then
/// renamed over `path`. Readers see either the old file or the complete new
/// one, never a partial file. On any failure (directory missing or not
/// writable, disk full, `path` is a directory, ...) the temporary file is
/// removed, an existing `path` is untouched, and std::runtime_error is thrown
/// with a message naming `path` and the system error.
void write_svg_atomically(const std::string& path, const std::string& svg);

}  // namespace dtmpc::plot
