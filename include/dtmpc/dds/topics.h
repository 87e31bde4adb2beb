#pragma once
// The ROS 2 topics of dtmpc (docs/ros2.md lists them with their types and QoS). On the wire each
// is "rt" + the name (dds/entities.h, ros_topic()).

#include <string>

namespace dtmpc::dds::topics {

// Inputs of `dtmpc node` (published by `dtmpc sim --dds` or a ROS 2 stack).
inline constexpr const char* kEgoState = "/dtmpc/ego_state";     ///< dtmpc_msgs/EgoState
inline constexpr const char* kOdometry = "/dtmpc/odom";          ///< nav_msgs/Odometry
inline constexpr const char* kObjects = "/dtmpc/objects";        ///< dtmpc_msgs/ObjectList
inline constexpr const char* kVisibility = "/dtmpc/visibility";  ///< dtmpc_msgs/Visibility
inline constexpr const char* kRoutes = "/dtmpc/routes";  ///< dtmpc_msgs/RouteArray, transient-local
inline constexpr const char* kWeightsOverride =
    "/dtmpc/weights_override";  ///< dtmpc_msgs/ManeuverWeights

// Outputs of `dtmpc node`.
inline constexpr const char* kPlan = "/dtmpc/plan";               ///< dtmpc_msgs/Plan
inline constexpr const char* kZPlanPath = "/dtmpc/paths/z_plan";  ///< nav_msgs/Path
inline constexpr const char* kMarkers = "/dtmpc/markers";    ///< visualization_msgs/MarkerArray
inline constexpr const char* kDiagnostics = "/diagnostics";  ///< diagnostic_msgs/DiagnosticArray

/// nav_msgs/Path of plan branch m: "/dtmpc/paths/branch_<m>".
inline std::string branch_path(int m) { return "/dtmpc/paths/branch_" + std::to_string(m); }

}  // namespace dtmpc::dds::topics
