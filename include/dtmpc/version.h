#pragma once

#include <string>

namespace dtmpc {

inline constexpr const char* kVersion = "0.1.0";

/// Compiler, Eigen and solver-library versions the planner library was built
/// with, one "name: version" per line. Transport libraries (Cyclone DDS) are
/// reported by the programs that use them (`dtmpc version`).
std::string build_info();

}  // namespace dtmpc
