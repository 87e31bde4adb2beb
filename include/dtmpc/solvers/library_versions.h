#pragma once
// Versions of the solver libraries this build links, each reported by its
// adapter (src/solvers/<backend>_solver.cc), so that only the adapter
// includes its library's headers.

#include <string>

namespace dtmpc {

std::string ipopt_library_version();  ///< e.g. "3.14.10 (linear solver MUMPS)"
std::string nlopt_library_version();  ///< e.g. "2.7.1"
std::string ceres_library_version();  ///< e.g. "2.1.0"

/// Compiler, Eigen and solver-library versions the planner library was built
/// with, one "name: version" per line. Transport libraries (Cyclone DDS) are
/// reported by the programs that use them (`dtmpc version`).
std::string build_info();

}  // namespace dtmpc
