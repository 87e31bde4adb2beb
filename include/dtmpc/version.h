#pragma once

#include <string>

namespace dtmpc {

inline constexpr const char* kVersion = "0.1.0";

/// Compiler and solver-library versions this binary was built with, one per line.
std::string build_info();

}  // namespace dtmpc
