#pragma once
// The one QoS function: rclcpp's defaults, mirrored explicitly (shared/ROS2-INTEROP.md) so that
// ROS 2 publishers and subscribers match dtmpc's: RELIABLE, VOLATILE, KEEP_LAST 10, data
// representation XCDR1 (what rmw_cyclonedds_cpp registers). The route map is TRANSIENT_LOCAL with
// depth 1, like a latched ROS map: a node that starts late still receives it.

#include "dtmpc/dds/entities.h"

namespace dtmpc::dds {

enum class Durability {
  kVolatile,        ///< samples go to readers matched at the time of writing
  kTransientLocal,  ///< the writer keeps its last sample for readers that join later
};

/// Reliable, keep-last (10 volatile, 1 transient-local), XCDR1. The reliability's
/// max_blocking_time is 100 ms; with keep-last history a write never blocks for a slow reader.
QosPtr ros_qos(Durability durability = Durability::kVolatile);

}  // namespace dtmpc::dds
