#pragma once
// The idlc-generated C types dtmpc exchanges (src/dds/CMakeLists.txt builds them from the .msg
// files of src/dds/dtmpc_msgs and src/dds/ros_interfaces), with their descriptors for
// OwnedSample, Reader and Writer (dds/entities.h). Short aliases: msg::Plan is
// dtmpc_msgs/msg/Plan (DDS type dtmpc_msgs::msg::dds_::Plan_).

#include "dtmpc/dds/entities.h"

#include "diagnostic_msgs/msg/DiagnosticArray.h"
#include "dtmpc_msgs/msg/EgoState.h"
#include "dtmpc_msgs/msg/ManeuverWeights.h"
#include "dtmpc_msgs/msg/ObjectList.h"
#include "dtmpc_msgs/msg/Plan.h"
#include "dtmpc_msgs/msg/RouteArray.h"
#include "dtmpc_msgs/msg/Visibility.h"
#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/Path.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace dtmpc::dds {

namespace msg {
using EgoState = dtmpc_msgs_msg_dds__EgoState_;
using Object = dtmpc_msgs_msg_dds__Object_;
using ObjectList = dtmpc_msgs_msg_dds__ObjectList_;
using Visibility = dtmpc_msgs_msg_dds__Visibility_;
using RouteArray = dtmpc_msgs_msg_dds__RouteArray_;
using ManeuverWeights = dtmpc_msgs_msg_dds__ManeuverWeights_;
using Plan = dtmpc_msgs_msg_dds__Plan_;
using Odometry = nav_msgs_msg_dds__Odometry_;
using Path = nav_msgs_msg_dds__Path_;
using Marker = visualization_msgs_msg_dds__Marker_;
using MarkerArray = visualization_msgs_msg_dds__MarkerArray_;
using DiagnosticArray = diagnostic_msgs_msg_dds__DiagnosticArray_;
}  // namespace msg

#define DTMPC_DDS_DESCRIPTOR(T, desc)                              \
  template <>                                                      \
  struct TypeDescriptor<T> {                                       \
    static const dds_topic_descriptor_t* get() { return &(desc); } \
  }

DTMPC_DDS_DESCRIPTOR(msg::EgoState, dtmpc_msgs_msg_dds__EgoState__desc);
DTMPC_DDS_DESCRIPTOR(msg::ObjectList, dtmpc_msgs_msg_dds__ObjectList__desc);
DTMPC_DDS_DESCRIPTOR(msg::Visibility, dtmpc_msgs_msg_dds__Visibility__desc);
DTMPC_DDS_DESCRIPTOR(msg::RouteArray, dtmpc_msgs_msg_dds__RouteArray__desc);
DTMPC_DDS_DESCRIPTOR(msg::ManeuverWeights, dtmpc_msgs_msg_dds__ManeuverWeights__desc);
DTMPC_DDS_DESCRIPTOR(msg::Plan, dtmpc_msgs_msg_dds__Plan__desc);
DTMPC_DDS_DESCRIPTOR(msg::Odometry, nav_msgs_msg_dds__Odometry__desc);
DTMPC_DDS_DESCRIPTOR(msg::Path, nav_msgs_msg_dds__Path__desc);
DTMPC_DDS_DESCRIPTOR(msg::Marker, visualization_msgs_msg_dds__Marker__desc);
DTMPC_DDS_DESCRIPTOR(msg::MarkerArray, visualization_msgs_msg_dds__MarkerArray__desc);
DTMPC_DDS_DESCRIPTOR(msg::DiagnosticArray, diagnostic_msgs_msg_dds__DiagnosticArray__desc);

#undef DTMPC_DDS_DESCRIPTOR

}  // namespace dtmpc::dds
