#include "dds_options.h"

#include <iostream>

#include "dtmpc/dds/entities.h"

namespace dtmpc::cli {

void add_dds_options(ArgParser& p) {
  p.option("domain", "ID", "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  p.option("frame-id", "FRAME", "frame_id of every stamped message", "map");
}

dds_domainid_t configure_dds(const ArgParser& p, const char* command, bool quiet) {
  dds_domainid_t domain = 0;
  try {
    domain = dds::resolve_domain(p.maybe("domain"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const dds::DdsConfigSource source = dds::ensure_dds_config();
  if (!quiet) {
    std::cerr << "dtmpc " << command << ": DDS domain " << domain << "; " << source.description
              << "\n";
  }
  return domain;
}

}  // namespace dtmpc::cli
