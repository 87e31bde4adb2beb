#include "dtmpc/version.h"

#include <sstream>

#include <Eigen/Core>
#include <ceres/version.h>
#include <dds/version.h>
#include <nlopt.hpp>

namespace dtmpc {

std::string build_info() {
  std::ostringstream out;
  int nlopt_major = 0, nlopt_minor = 0, nlopt_bugfix = 0;
  nlopt::version(nlopt_major, nlopt_minor, nlopt_bugfix);
  out << "compiler: g++ " << __VERSION__ << "\n"
      << "eigen: " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
      << EIGEN_MINOR_VERSION << "\n"
      << "ceres: " << CERES_VERSION_STRING << "\n"
      << "nlopt: " << nlopt_major << "." << nlopt_minor << "." << nlopt_bugfix << "\n"
      << "ipopt: " << DTMPC_IPOPT_VERSION << " (linear solver MUMPS)\n"
      << "cyclonedds: " << DDS_VERSION << "\n";
  return out.str();
}

}  // namespace dtmpc
