#pragma once
// Colours of dtmpc's figures: the Okabe-Ito palette and the default colour
// cycle of Figure (figure.h). Every colour is an SVG hex string.

#include <cstddef>
#include <string_view>

namespace dtmpc::plot {

/// The Okabe-Ito palette (Okabe & Ito 2008), distinguishable under the common
/// forms of colour-vision deficiency. Hex strings usable as SVG colours.
namespace okabe_ito {
inline constexpr std::string_view kBlack = "#000000";
inline constexpr std::string_view kOrange = "#E69F00";
inline constexpr std::string_view kSkyBlue = "#56B4E9";
inline constexpr std::string_view kBluishGreen = "#009E73";
inline constexpr std::string_view kYellow = "#F0E442";
inline constexpr std::string_view kBlue = "#0072B2";
inline constexpr std::string_view kVermillion = "#D55E00";
inline constexpr std::string_view kReddishPurple = "#CC79A7";
}  // namespace okabe_ito

/// Number of colours in the default cycle.
inline constexpr std::size_t kPaletteSize = 8;

/// The default colour cycle: Okabe-Ito ordered for lines on white (blue,
/// vermillion, bluish green, reddish purple, orange, sky blue, black, and the
/// low-contrast yellow last). `index` wraps around modulo kPaletteSize.
std::string_view palette_color(std::size_t index);

}  // namespace dtmpc::plot
