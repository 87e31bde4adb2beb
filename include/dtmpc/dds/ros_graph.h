#pragma once
// A dtmpc process as a node of the ROS 2 graph (docs/ros2.md, "What a ROS 2 user sees"). ROS 2
// tools list topics from DDS discovery alone, but nodes from the graph information every rmw
// participant publishes on the DDS topic "ros_discovery_info" (no "rt/" prefix):
// rmw_dds_common/msg/ParticipantEntitiesInfo — the participant's gid and, per node in it, the
// node's name, namespace and the gids of its readers and writers. With it `ros2 node list` shows
// the node and `ros2 topic info -v` names it as the publisher or subscriber of each endpoint
// (an endpoint of no listed node shows as _NODE_NAME_UNKNOWN_). A gid is the entity's 16-byte DDS
// GUID as on the wire (prefix, then entity id), the way rmw_cyclonedds_cpp and rmw_fastrtps_cpp
// both fill it. QoS as rmw's: reliable, transient-local, keep last 1, so a tool started later
// still learns the node; the participant's user data "enclave=/;" (make_participant()) is what
// makes rmw take a participant into its graph at all.
//
// The Gid message changed between distributions: 24 bytes (the GUID, then 8 zero bytes) up to
// Humble, 16 from Iron on. The type name is the same and no type information travels, so each
// side decodes the other's samples wrongly: publish the layout of the distribution on the domain.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "dtmpc/dds/entities.h"

namespace dtmpc::dds {

/// rmw_dds_common's message layout of a ROS 2 distribution.
enum class RosGraphLayout {
  kHumble,  ///< Gid of 24 bytes: Foxy, Galactic, Humble
  kJazzy,   ///< Gid of 16 bytes: Iron, Jazzy, Kilted, Rolling
};

/// The layout of ROS 2 distribution `distro` (lower case). Throws std::invalid_argument naming the
/// distributions it knows.
RosGraphLayout ros_graph_layout(const std::string& distro);

/// The distribution assumed when none is given: ROS_DISTRO when it is set (a shell in which ROS 2
/// was sourced), else "jazzy".
std::string default_ros_distro();

/// Throws std::invalid_argument unless `name` is a ROS 2 node name (letters, digits and
/// underscores, not starting with a digit, at most 256 characters) and `ns` a namespace ("/", or
/// "/" followed by such names separated by "/").
void check_ros_node_name(const std::string& name, const std::string& ns);

/// The topic descriptor of rmw_dds_common/msg/ParticipantEntitiesInfo in `layout`, type name
/// "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_" either way (the C types are those of the
/// generated headers rmw_dds_common/msg/ParticipantEntitiesInfo.h and, for kHumble,
/// rmw_dds_common_humble/msg/ParticipantEntitiesInfo.h).
const dds_topic_descriptor_t* participant_entities_info_descriptor(RosGraphLayout layout);

/// Who a dtmpc process is in the ROS 2 graph.
struct RosNodeIdentity {
  std::string name;      ///< node name, e.g. "dtmpc_node"
  std::string ns = "/";  ///< node namespace
  RosGraphLayout layout = RosGraphLayout::kJazzy;
};

class RosGraphNode {
 public:
  /// A writer of ros_discovery_info in `participant` for the node `ns`/`name` (checked with
  /// check_ros_node_name()). Nothing is published before publish(). Throws DdsError or
  /// std::invalid_argument.
  RosGraphNode(dds_entity_t participant, const RosNodeIdentity& identity);

  /// Counts `entity` (a reader or a writer of `participant`) among the node's endpoints.
  void add_reader(dds_entity_t entity);
  void add_writer(dds_entity_t entity);

  /// Publishes the participant's entities: its gid and this node with every endpoint added so
  /// far (the ros_discovery_info writer belongs to the participant, not to the node, as in rmw).
  /// Call once the endpoints exist, and again after adding more.
  void publish();

  /// Publishes again when a reader of ros_discovery_info has matched since the last publication
  /// (a ROS 2 tool started after this process); returns whether it did. Such a reader is owed the
  /// last sample as transient-local history, which Fast DDS 2.9 readers do not always receive
  /// from a Cyclone writer; a live sample they do. Cheap: one status read. Call it from the
  /// process's loop.
  bool publish_to_new_readers();

  /// Waits up to `timeout` until every reader matched so far has acknowledged the published
  /// graph (dds_wait_for_acks); false when one has not. A short-lived process (dtmpc sim --dds)
  /// calls it before it leaves, so a ROS 2 tool that matched it has learnt its node by then.
  bool wait_for_acks(std::chrono::milliseconds timeout);

  /// The gid of `entity` as rmw puts it on the wire in `layout` (the DDS GUID, zero-padded).
  static std::vector<uint8_t> gid(dds_entity_t entity, RosGraphLayout layout);

 private:
  dds_entity_t participant_;
  std::string name_, ns_;
  RosGraphLayout layout_;
  std::vector<dds_guid_t> readers_, writers_;
  Entity topic_, writer_;
  uint32_t readers_published_to_ = 0;  ///< total_count of matched readers at the last publish()
};

}  // namespace dtmpc::dds
