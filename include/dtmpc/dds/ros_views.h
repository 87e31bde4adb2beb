#pragma once
// Standard ROS 2 views of a replan for the tools (RViz, Foxglove, rqt_robot_monitor), one way
// from dtmpc to ROS: nav_msgs/Path per branch and for the Z-plan, a visualization_msgs/MarkerArray
// of the scene, and diagnostic_msgs/DiagnosticArray for the node's health. The dtmpc_msgs/Plan
// (dds/adapter.h) carries the full record; these carry what the tools can draw.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dtmpc/dds/types.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/planner/replan_record.h"

namespace dtmpc::dds {

/// Branch `branch` of `plan` as a path: one pose per support point 0..N (stamp t_s + i t_s,
/// position x, y, orientation the heading psi about z).
void encode_path(const Plan& plan, int branch, double t_s, const std::string& frame_id,
                 msg::Path* out);
/// The Z-plan's positions (every t_s from support point start_index until standstill; the
/// orientation follows the path). An empty path clears the display.
void encode_path(const ZPlan& z_plan, double t_s, double sample_time_s, const std::string& frame_id,
                 msg::Path* out);

/// Marker namespaces of encode_markers (docs/ros2.md lists them with their colours).
inline constexpr const char* kMarkerNamespaces[] = {"ego",      "objects", "predictions",
                                                    "branches", "labels",  "z_plan"};

/// The scene of a replan: a DELETEALL marker first (so markers of vanished objects and branches
/// go), then the ego's three collision circles at x_0 ("ego"), each predicted object's occupancy
/// ellipse (the record's, enlarged by config.ocp.ellipse_epsilon_m) at support point 0 with
/// opacity growing with its existence probability ("objects") and its predicted centre line
/// ("predictions"), every branch as a line strip ("branches") with a text "<maneuver>
/// w=<weight>" at its end ("labels"), and the Z-plan ("z_plan"). `record` is the step's
/// (make_replan_record); `config` gives the ego's body and epsilon.
void encode_markers(const PlannerStep& step, const ReplanRecord& record, const RunConfig& config,
                    const std::string& frame_id, msg::MarkerArray* out);

/// One diagnostic_msgs/DiagnosticStatus.
struct DiagnosticEntry {
  enum Level : uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };
  Level level = kOk;
  std::string name;  ///< e.g. "dtmpc_node: inputs"
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;
};

/// header.stamp t_s and an empty header.frame_id, as ROS's diagnostic_updater publishes them
/// (diagnostics are about a node, not in a frame).
void encode_diagnostics(const std::vector<DiagnosticEntry>& entries, double t_s,
                        const std::string& hardware_id, msg::DiagnosticArray* out);

}  // namespace dtmpc::dds
