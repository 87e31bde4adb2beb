#pragma once
// SVG text of a figure and the text metrics the layout assumes: pixel and
// style numbers, attributes, <text> elements. Every piece of user text goes
// through xml_escape() here.

#include <string>
#include <string_view>

#include "dtmpc/plot/figure.h"

#include "utf8.h"

namespace dtmpc::plot::internal {

inline constexpr double kFontPx = 11.0;
inline constexpr double kCharWidth = 0.62;  // average glyph advance / font size (sans-serif)
inline constexpr double kTickLengthPx = 5.0;
inline constexpr const char* kFontFamily = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Estimated width of `s` at `font_px` [px].
inline double text_width_px(std::string_view s, double font_px) {
  return static_cast<double>(code_points(s)) * kCharWidth * font_px;
}

/// Pixel coordinate with at most two decimals, no trailing zeros, never "-0".
std::string px(double v);
/// A style number (width, opacity, radius): four significant digits.
std::string num(double v);
/// ` name="value"`, the value escaped.
std::string attr(std::string_view name, std::string_view value);
/// An SVG paint: the colour, "none" if empty.
std::string paint(const std::string& color);
/// stroke-dasharray for a line `width` px wide.
std::string dash_array(double width);
const char* anchor_name(TextAnchor a);
/// A <text> element at pixel (x, y) with `extra` attributes (already escaped).
std::string text_element(double x, double y, std::string_view text, const char* anchor,
                         std::string_view extra = {});

}  // namespace dtmpc::plot::internal
