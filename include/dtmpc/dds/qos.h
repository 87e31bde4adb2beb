#pragma once
// The QoS of dtmpc's endpoints, in one place (docs/ros2.md lists them per topic). Mirrored
// explicitly from rclcpp so that ROS 2 publishers and subscribers match dtmpc's,
// every one with data representation XCDR1 (what rmw_cyclonedds_cpp
// and rmw_fastrtps_cpp put on the wire):
//   - ros_qos(): rclcpp's default, RELIABLE, VOLATILE, KEEP_LAST 10 — the outputs, and the inputs
//     that are commands rather than measurements (weights override);
//   - ros_qos(kTransientLocal): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, like a latched ROS map
//     (the route map; rmw's ros_discovery_info): a reader that joins late still receives it;
//     the simulator's perception writers keep their last 10 so (ros_qos(kTransientLocal, 10));
//   - sensor_qos(): rclcpp's SensorDataQoS for the readers of measurements (odometry, ego state,
//     objects, visibility), BEST_EFFORT, VOLATILE, KEEP_LAST. A best-effort reader matches
//     best-effort and reliable writers alike (DDS matches when the offered reliability is at
//     least the requested one), so a SensorDataQoS publisher and a default one both reach the
//     node; samples lost on the way are not resent (dds/input_reader.h adds a reliable reader
//     for the writers that offer resends).

#include "dtmpc/dds/entities.h"

namespace dtmpc::dds {

enum class Durability {
  kVolatile,        ///< samples go to readers matched at the time of writing
  kTransientLocal,  ///< the writer keeps its last sample for readers that join later
};

/// Reliable, keep-last `depth` (0: 10 volatile, 1 transient-local), XCDR1. The reliability's
/// max_blocking_time is 100 ms; with keep-last history a write never blocks for a slow reader (a
/// sample not yet acknowledged when `depth` newer ones were written is no longer resent).
QosPtr ros_qos(Durability durability = Durability::kVolatile, int32_t depth = 0);

/// Best-effort, volatile, keep last 10, XCDR1: rclcpp's SensorDataQoS (whose depth is 5; a
/// reader's depth is its own and does not take part in matching).
QosPtr sensor_qos();

}  // namespace dtmpc::dds
