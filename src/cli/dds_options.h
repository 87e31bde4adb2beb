#pragma once
// Options shared by the DDS subcommands (node, sim): the domain and the DDS configuration.

#include <dds/dds.h>

#include "args.h"

namespace dtmpc::cli {

void add_dds_options(ArgParser& p);
/// Sets up the DDS configuration (CYCLONEDDS_URI, dds/entities.h) and returns the domain of
/// --domain, else ROS_DOMAIN_ID, else 0; prints where both come from on `log` unless quiet.
dds_domainid_t configure_dds(const ArgParser& p, const char* command, bool quiet);

}  // namespace dtmpc::cli
