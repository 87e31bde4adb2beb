#pragma once

namespace dtmpc {

inline constexpr const char* kVersion = "0.1.0";

}  // namespace dtmpc
