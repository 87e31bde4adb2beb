// The default colour cycle (palette.h).

#include "dtmpc/plot/palette.h"

#include <array>

namespace dtmpc::plot {

std::string_view palette_color(std::size_t index) {
  static constexpr std::array<std::string_view, kPaletteSize> kCycle = {
      okabe_ito::kBlue,          okabe_ito::kVermillion, okabe_ito::kBluishGreen,
      okabe_ito::kReddishPurple, okabe_ito::kOrange,     okabe_ito::kSkyBlue,
      okabe_ito::kBlack,         okabe_ito::kYellow};
  return kCycle[index % kPaletteSize];
}

}  // namespace dtmpc::plot
