#include "dtmpc/dds/ros_views.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/safety/collision_ellipse.h"

#include "idl_util.h"

namespace dtmpc::dds {
namespace {

std_msgs_msg_dds__Header_ header(double t_s, const std::string& frame_id) {
  return {to_stamp(t_s), dup(frame_id)};
}

geometry_msgs_msg_dds__Quaternion_ yaw_quaternion(double yaw) {
  return {0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
}

geometry_msgs_msg_dds__PoseStamped_ pose(double t_s, const std::string& frame_id, double x,
                                         double y, double yaw) {
  return {header(t_s, frame_id), {{x, y, 0.0}, yaw_quaternion(yaw)}};
}

/// A marker with every string set (ROS tools expect "", never null) and the identity pose.
void init_marker(msg::Marker& m, double t_s, const std::string& frame_id, const char* ns, int id,
                 int type) {
  m.header = header(t_s, frame_id);
  m.ns = dup(ns);
  m.id = id;
  m.type = type;
  m.action = visualization_msgs_msg_dds__Marker_Constants_ADD;
  m.pose.orientation.w = 1.0;
  m.texture_resource = dup("");
  m.texture.header.frame_id = dup("");
  m.texture.format = dup("");
  m.text = dup("");
  m.mesh_resource = dup("");
  m.mesh_file.filename = dup("");
}

using Color = std_msgs_msg_dds__ColorRGBA_;
constexpr Color kEgo{0.13f, 0.47f, 0.71f, 0.6f};
constexpr Color kObject{1.0f, 0.5f, 0.05f, 1.0f};
constexpr Color kZPlan{0.84f, 0.15f, 0.16f, 1.0f};
constexpr Color kBranches[] = {{0.17f, 0.63f, 0.17f, 1.0f},
                               {0.58f, 0.40f, 0.74f, 1.0f},
                               {0.55f, 0.34f, 0.29f, 1.0f},
                               {0.09f, 0.75f, 0.81f, 1.0f}};

}  // namespace

void encode_path(const Plan& plan, int branch, double t_s, const std::string& frame_id,
                 msg::Path* out) {
  out->header = header(t_s, frame_id);
  const BranchTrajectory& b = plan.branches.at(branch);
  const int n = b.nx == 0 ? 0 : static_cast<int>(b.states.size()) / b.nx;
  auto poses = resize(out->poses, n);
  for (int i = 0; i < n; ++i) {
    const double* x = b.state(i);
    poses[i] = pose(t_s + i * plan.sample_time_s, frame_id, x[0], x[1], x[2]);
  }
}

void encode_path(const ZPlan& z, double t_s, double sample_time_s, const std::string& frame_id,
                 msg::Path* out) {
  out->header = header(t_s, frame_id);
  auto poses = resize(out->poses, z.path.size());
  for (size_t i = 0; i < z.path.size(); ++i) {
    const size_t j = i + 1 < z.path.size() ? i + 1 : i;
    const size_t h = j > 0 ? j - 1 : 0;
    const Eigen::Vector2d d = z.path[j] - z.path[h];
    const double yaw = d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0;
    poses[i] = pose(t_s + (z.start_index + static_cast<double>(i)) * sample_time_s, frame_id,
                    z.path[i].x(), z.path[i].y(), yaw);
  }
}

void encode_markers(const PlannerStep& p, const ReplanRecord& record, const RunConfig& config,
                    const std::string& frame_id, msg::MarkerArray* out) {
  if (record.predictions.size() != p.scene.objects.size()) {
    throw std::logic_error("encode_markers: the record has " +
                           std::to_string(record.predictions.size()) + " predictions for " +
                           std::to_string(p.scene.objects.size()) + " objects");
  }
  const OcpOptions& o = config.ocp;
  const double t = p.time_s;
  const int nx = p.x0.empty() ? 0 : static_cast<int>(p.x0.size());
  const EgoCircles circles = EgoCircles::covering(o.vehicle.length_m, o.vehicle.width_m);
  size_t count = 1 + 2 * p.scene.objects.size() + 2 * p.plan.num_branches() + 1;
  if (nx > 0) count += 3;
  auto markers = resize(out->markers, count);
  size_t n = 0;
  {
    msg::Marker& m = markers[n++];
    init_marker(m, t, frame_id, "", 0, visualization_msgs_msg_dds__Marker_Constants_CUBE);
    m.action = visualization_msgs_msg_dds__Marker_Constants_DELETEALL;
  }
  if (nx > 0) {
    for (int c = 0; c < 3; ++c) {
      msg::Marker& m = markers[n++];
      init_marker(m, t, frame_id, "ego", c, visualization_msgs_msg_dds__Marker_Constants_CYLINDER);
      ego_circle_center(p.x0[0], p.x0[1], p.x0[2], circles, c, &m.pose.position.x,
                        &m.pose.position.y);
      m.scale = {2.0 * circles.radius_m, 2.0 * circles.radius_m, 0.1};
      m.color = kEgo;
    }
  }
  for (size_t i = 0; i < p.scene.objects.size(); ++i) {
    const ObjectPrediction& ob = p.scene.objects[i];
    msg::Marker& e = markers[n++];
    init_marker(e, t, frame_id, "objects", static_cast<int>(i),
                visualization_msgs_msg_dds__Marker_Constants_CYLINDER);
    msg::Marker& line = markers[n++];
    init_marker(line, t, frame_id, "predictions", static_cast<int>(i),
                visualization_msgs_msg_dds__Marker_Constants_LINE_STRIP);
    line.scale.x = 0.1;
    line.color = kObject;
    line.color.a = 0.5f;
    if (ob.samples.empty() || record.predictions[i].ellipse_m.empty()) continue;
    const ObjectPrediction::Sample& s0 = ob.samples[0];
    const std::array<double, 2>& ell = record.predictions[i].ellipse_m[0];
    e.pose = {{s0.x_m, s0.y_m, 0.0}, yaw_quaternion(s0.heading_rad)};
    e.scale = {2.0 * (ell[0] + o.ellipse_epsilon_m), 2.0 * (ell[1] + o.ellipse_epsilon_m), 0.05};
    e.color = kObject;
    e.color.a = static_cast<float>(0.15 + 0.6 * ob.existence_probability);
    auto pts = resize(line.points, ob.samples.size());
    for (size_t j = 0; j < ob.samples.size(); ++j) {
      pts[j] = {ob.samples[j].x_m, ob.samples[j].y_m, 0.0};
    }
  }
  for (int b = 0; b < p.plan.num_branches(); ++b) {
    const BranchTrajectory& br = p.plan.branches[b];
    msg::Marker& line = markers[n++];
    init_marker(line, t, frame_id, "branches", b,
                visualization_msgs_msg_dds__Marker_Constants_LINE_STRIP);
    line.scale.x = 0.2;
    line.color = kBranches[b % 4];
    const int rows = br.nx == 0 ? 0 : static_cast<int>(br.states.size()) / br.nx;
    auto pts = resize(line.points, rows);
    for (int i = 0; i < rows; ++i) pts[i] = {br.state(i)[0], br.state(i)[1], 0.0};
    msg::Marker& label = markers[n++];
    init_marker(label, t, frame_id, "labels", b,
                visualization_msgs_msg_dds__Marker_Constants_TEXT_VIEW_FACING);
    if (rows > 0) {
      label.pose.position = {br.state(rows - 1)[0], br.state(rows - 1)[1], 1.0};
    }
    label.scale.z = 1.0;
    label.color = kBranches[b % 4];
    char text[128];
    std::snprintf(text, sizeof text, "%s w=%.2f", p.plan.maneuver_names[b].c_str(),
                  p.plan.weights[b]);
    dds_free(label.text);
    label.text = dup(text);
  }
  {
    msg::Marker& z = markers[n++];
    init_marker(z, t, frame_id, "z_plan", 0,
                visualization_msgs_msg_dds__Marker_Constants_LINE_STRIP);
    z.scale.x = 0.25;
    z.color = kZPlan;
    auto pts = resize(z.points, p.z_plan.path.size());
    for (size_t i = 0; i < p.z_plan.path.size(); ++i) {
      pts[i] = {p.z_plan.path[i].x(), p.z_plan.path[i].y(), 0.05};
    }
  }
  out->markers._length = static_cast<uint32_t>(n);
}

void encode_diagnostics(const std::vector<DiagnosticEntry>& entries, double t_s,
                        const std::string& hardware_id, msg::DiagnosticArray* out) {
  out->header = header(t_s, "");
  auto status = resize(out->status, entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    const DiagnosticEntry& e = entries[i];
    status[i].level = e.level;
    status[i].name = dup(e.name);
    status[i].message = dup(e.message);
    status[i].hardware_id = dup(hardware_id);
    auto values = resize(status[i].values, e.values.size());
    for (size_t v = 0; v < e.values.size(); ++v) {
      values[v] = {dup(e.values[v].first), dup(e.values[v].second)};
    }
  }
}

}  // namespace dtmpc::dds
