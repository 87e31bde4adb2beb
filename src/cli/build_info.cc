#include "build_info.h"

#include <dds/version.h>

#include "dtmpc/solvers/library_versions.h"

namespace dtmpc::cli {

std::string program_build_info() { return build_info() + "cyclonedds: " + DDS_VERSION + "\n"; }

}  // namespace dtmpc::cli
