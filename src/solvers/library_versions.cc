#include "dtmpc/solvers/library_versions.h"

#include <sstream>

#include <Eigen/Core>

namespace dtmpc {

std::string build_info() {
  std::ostringstream out;
  out << "compiler: g++ " << __VERSION__ << "\n"
      << "eigen: " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
      << EIGEN_MINOR_VERSION << "\n"
      << "ceres: " << ceres_library_version() << "\n"
      << "nlopt: " << nlopt_library_version() << "\n"
      << "ipopt: " << ipopt_library_version() << "\n";
  return out.str();
}

}  // namespace dtmpc
