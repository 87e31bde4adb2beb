#pragma once
// UTF-8 text measures shared by the table padding and the figure text widths.

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace dtmpc::plot::internal {

// Number of UTF-8 code points (bytes that are not continuation bytes).
inline std::size_t code_points(std::string_view s) {
  return static_cast<std::size_t>(std::count_if(
      s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace dtmpc::plot::internal
