#pragma once
// The one adapter between dtmpc's structs and the idlc types of dtmpc_msgs (and nav_msgs/Odometry
// as an alternative ego input). encode() fills an OwnedSample; decode() reads a received sample,
// checks it semantically and either fills the dtmpc struct or returns false with *error naming
// the field and the reason, e.g. "objects[2].existence_probability must lie in [0, 1], got 1.5".
// Decoders never throw on bad data and never keep pointers into the sample.
//
// The mapping is one to one with the run log (src/runlog/run_log.cc, docs/ros2.md): a Plan carries
// every quantity of the replan record under the record's names, so that
// plan_record_to_json(decode(encode(step, record))) == plan_record_to_json(step, record), and the
// perception inputs carry the record's "perception" block. Units are SI, times are the simulation
// or measurement clock of the stamps (builtin_interfaces/Time, t = sec + nanosec 1e-9).
//
// Standard ROS views of a plan for RViz and Foxglove (nav_msgs/Path, MarkerArray) and the node's
// DiagnosticArray are in dds/ros_views.h.

#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dtmpc/dds/stamp.h"
#include "dtmpc/dds/types.h"
#include "dtmpc/environment/perception.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/planner/replan_record.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc::dds {

/// The frame_id of the messages with positions (plan, paths, markers, inputs): the scenario's
/// Cartesian frame. /diagnostics has an empty frame_id (ros_views.h), by ROS convention.
inline constexpr const char* kDefaultFrameId = "map";

/// What the receiver of inputs knows, for checking them: the routes objects may follow, the
/// scenario's intersections (the order of Visibility::crossing_visible_m) and k.
struct InputSchema {
  std::set<std::string> route_ids;
  std::vector<std::string> intersection_ids;
  int pinned_steps = 2;

  static InputSchema of(const Scenario& scenario);
};

/// A measured ego state with its covariance (EgoState or Odometry).
struct EgoMeasurement {
  double time_s = 0.0;        ///< measurement time [s]
  std::vector<double> state;  ///< Perception::ego_state: [x, y, psi, v] or [.., v_y, r]
  /// Covariance of (x, y, psi, v, v_y, r), row-major [SI^2].
  std::array<double, 36> covariance{};
  /// The k inputs the vehicle executes from time_s on, k * {delta, a, s_dot}; empty: unknown.
  std::vector<double> pinned;
};

/// The visibility part of a Perception.
struct VisibilityMeasurement {
  double time_s = 0.0;
  double ego_visible_m = 0.0;
  std::vector<double> crossing_visible_m;
};

/// The perceived objects of a Perception, with their stamp.
struct ObjectsMeasurement {
  double time_s = 0.0;
  std::vector<PerceivedObject> objects;
};

// ---- inputs of the node (the simulator encodes, the node decodes) ----

void encode(const EgoMeasurement& ego, const std::string& frame_id, msg::EgoState* out);
bool decode(const msg::EgoState& in, const InputSchema& schema, EgoMeasurement* out,
            std::string* error);
/// nav_msgs/Odometry: position and yaw of pose.pose, twist.twist (linear.x = v, linear.y = v_y,
/// angular.z = r, in the body frame as REP 105 puts them) and the matching covariance entries.
/// The orientation must be a quaternion of non-zero norm.
bool decode(const msg::Odometry& in, EgoMeasurement* out, std::string* error);

/// Each object as an Object with one route hypothesis of probability 1 and class CAR.
void encode(const ObjectsMeasurement& objects, const std::string& frame_id, msg::ObjectList* out);
/// Checks as Perception::IsValid does plus the route hypotheses (known routes, probabilities in
/// [0, 1] summing to at most 1, object_class a CLASS_* value) and expands several hypotheses of
/// one object into objects "<id>@<route>" (see Object.msg).
bool decode(const msg::ObjectList& in, const InputSchema& schema, ObjectsMeasurement* out,
            std::string* error);

void encode(const VisibilityMeasurement& v, const std::vector<std::string>& intersection_ids,
            const std::string& frame_id, msg::Visibility* out);
bool decode(const msg::Visibility& in, const InputSchema& schema, VisibilityMeasurement* out,
            std::string* error);

/// The scenario's routes (centre-line vertices as given, speed limit, lane half-width).
void encode(const std::vector<RouteSpec>& routes, double time_s, const std::string& frame_id,
            msg::RouteArray* out);
/// Routes with unique non-empty ids, positive speed limits and half-widths, and centre lines
/// Route accepts.
bool decode(const msg::RouteArray& in, std::vector<RouteSpec>* out, std::string* error);

/// Maneuver name -> weight; empty clears the override. Names unique and non-empty, weights finite
/// and >= 0, not all zero.
bool decode(const msg::ManeuverWeights& in, std::map<std::string, double>* out, std::string* error);

// ---- the plan (the node encodes, the simulator and the dashboard decode) ----

/// A replan of a node: the fields of `step` and of its record (made once by make_replan_record:
/// index, verdict, collision distances, the predictions' sigmas and ellipses), state dimension nx
/// of the planner model.
void encode(const PlannerStep& step, const ReplanRecord& record, int nx,
            const std::string& frame_id, msg::Plan* out);

/// The PlannerStep a Plan describes, complete for the run summary and for executing it: time,
/// acceptance, note, x0, pinned inputs, every branch, the Z-plan, the scene's maneuvers,
/// visibility and yield points and predicted objects, the evaluation's chance rows, violations,
/// margins and costs, the solver summary and budget; and its record as the wire carries it (the
/// sender's verdict, collision distances, sigmas and ellipses: nothing is recomputed with the
/// receiver's tolerance or risk). Checks the layout against `config` (N, k, the planner model's
/// nx), for an accepted plan that every state and input is finite, and that every prediction
/// column has one entry per support point. *index receives the node's replan number
/// (record->index).
bool decode(const msg::Plan& in, const RunConfig& config, PlannerStep* out, ReplanRecord* record,
            std::string* error);

}  // namespace dtmpc::dds
