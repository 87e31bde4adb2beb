#include "dds_options.h"

#include <iostream>

#include "dtmpc/dds/entities.h"

namespace dtmpc::cli {

void add_dds_options(ArgParser& p, const char* node_name) {
  p.option("domain", "ID", "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  p.option("frame-id", "FRAME",
           "frame_id of the messages with positions (plan, paths, markers, inputs); "
           "/diagnostics carries none, by ROS convention",
           "map");
  p.option("node-name", "NAME", "the node name ROS 2 tools list (ros_discovery_info)", node_name);
  p.option("namespace", "NS", "the node's ROS 2 namespace", "/");
  p.option("ros-distro", "DISTRO",
           "the ROS 2 distribution whose graph messages to publish: jazzy (also iron, kilted,\n"
           "rolling) or humble (also foxy, galactic) (default: ROS_DISTRO, else jazzy)");
}

dds::RosNodeIdentity ros_identity(const ArgParser& p) {
  dds::RosNodeIdentity id;
  id.name = p.get("node-name");
  id.ns = p.get("namespace");
  const std::optional<std::string> given = p.maybe("ros-distro");
  try {
    id.layout = dds::ros_graph_layout(given.value_or(dds::default_ros_distro()));
  } catch (const std::invalid_argument& e) {
    throw UsageError(given
                         ? std::string("--ros-distro: ") + e.what()
                         : std::string("ROS_DISTRO: ") + e.what() + " (--ros-distro overrides it)");
  }
  try {
    dds::check_ros_node_name(id.name, id.ns);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--node-name / --namespace: ") + e.what());
  }
  return id;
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
