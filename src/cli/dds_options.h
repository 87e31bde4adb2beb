#pragma once
// Options shared by the DDS subcommands (node, sim): the domain, the DDS configuration and who
// the process is in the ROS 2 graph.

#include <dds/dds.h>

#include "dtmpc/dds/ros_graph.h"

#include "args.h"

namespace dtmpc::cli {

/// --domain, --frame-id, --node-name (default `node_name`), --namespace, --ros-distro.
void add_dds_options(ArgParser& p, const char* node_name);
/// The ROS 2 node identity of --node-name, --namespace and --ros-distro; throws UsageError naming
/// the option.
dds::RosNodeIdentity ros_identity(const ArgParser& p);
/// Sets up the DDS configuration (CYCLONEDDS_URI, dds/entities.h) and returns the domain of
/// --domain, else ROS_DOMAIN_ID, else 0; prints where both come from on `log` unless quiet.
dds_domainid_t configure_dds(const ArgParser& p, const char* command, bool quiet);

}  // namespace dtmpc::cli
