#pragma once
// A CommonRoad scenario file (format 2020a, XML; the schema is
// XML_commonRoad_XSD.xsd of the CommonRoad project) read into plain data:
// the lanelet network, traffic signs, obstacles with their recorded
// trajectories, and the planning problems. Parsed with tinyxml2.
//
// Strictness, as for dtmpc's JSON scenarios: every element is either read,
// or named in a warning with its line ("ignored: ..."), or refused with an
// ImportError naming the file, the line and the reason. Metadata that does
// not affect driving (location, scenarioTags, laneletType, lineMarking) is
// read over without a warning. Units are CommonRoad's: m, rad, m/s, and
// integer time steps of `time_step_s`.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace dtmpc::commonroad {

/// A CommonRoad file dtmpc cannot use. what() is "<file>:<line>: <reason>"
/// (line 0: the whole file).
struct ImportError : std::runtime_error {
  ImportError(std::string file, int line, std::string reason);
  std::string file;
  int line = 0;
  std::string reason;
};

/// Something read over: "<file>:<line>: <message>".
struct Warning {
  int line = 0;
  std::string message;
};

struct Lanelet {
  std::string id;
  int line = 0;
  std::vector<Eigen::Vector2d> left, right;  ///< bounds, the same number of points (>= 2)
  std::vector<std::string> predecessors, successors;
  std::optional<std::string> adjacent_left, adjacent_right;  ///< same driving direction only
  std::vector<std::string> traffic_signs;                    ///< trafficSignRef ids
  std::vector<std::string> traffic_lights;                   ///< trafficLightRef ids

  std::vector<Eigen::Vector2d> centerline() const;  ///< (left_i + right_i) / 2
  std::vector<Eigen::Vector2d> polygon() const;     ///< left bound, then the right one reversed
  double length() const;                            ///< of the centerline [m]
};

struct TrafficSign {
  std::string id;
  int line = 0;
  std::optional<double> max_speed_mps;  ///< a maximum-speed element (274 / R2-1)
};

/// One obstacle state (time step, position of the shape's reference point,
/// orientation, velocity along it).
struct ObstacleState {
  int time_step = 0;
  int line = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double orientation_rad = 0.0;
  double velocity_mps = 0.0;
};

struct Obstacle {
  std::string id;
  int line = 0;
  bool dynamic = false;
  std::string type;  ///< e.g. "car", "parkedVehicle"
  /// The rectangle: length along, width across the obstacle's orientation,
  /// centred at `shape_center` (in the obstacle's frame), turned by
  /// `shape_orientation_rad` relative to it.
  double length_m = 0.0, width_m = 0.0;
  Eigen::Vector2d shape_center = Eigen::Vector2d::Zero();
  double shape_orientation_rad = 0.0;
  ObstacleState initial;
  std::vector<ObstacleState> trajectory;  ///< dynamic obstacles; after `initial`
};

struct Interval {
  double lo = 0.0, hi = 0.0;
};

struct GoalState {
  int line = 0;
  std::optional<Interval> time_steps;  ///< integer time steps, closed
  std::optional<Interval> velocity_mps;
  std::optional<Interval> orientation_rad;
  std::vector<std::vector<Eigen::Vector2d>> polygons;  ///< rectangles and polygons
  struct Circle {
    Eigen::Vector2d center;
    double radius_m;
  };
  std::vector<Circle> circles;
  std::vector<std::string> lanelets;  ///< position given as lanelet refs
  int position_line = 0;
  bool has_position() const { return !polygons.empty() || !circles.empty() || !lanelets.empty(); }
};

struct PlanningProblem {
  std::string id;
  int line = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double orientation_rad = 0.0;
  double velocity_mps = 0.0;
  int time_step = 0;
  std::vector<GoalState> goals;  ///< at least one; reached when any is
};

/// An intersection's incoming lanelet and its straight successors (used to
/// follow a goal that has no position straight through).
struct Incoming {
  std::string lanelet;
  std::vector<std::string> straight;
};

struct Document {
  std::string file;
  std::string benchmark_id;
  std::string version;
  double time_step_s = 0.1;
  std::map<std::string, Lanelet> lanelets;
  std::vector<std::string> lanelet_order;  ///< ids in file order
  std::map<std::string, TrafficSign> signs;
  std::map<std::string, int> traffic_lights;  ///< id -> line
  std::vector<Incoming> incomings;
  std::vector<Obstacle> obstacles;
  std::vector<PlanningProblem> planning_problems;
  std::vector<Warning> warnings;
};

/// Largest file read_document() accepts [bytes] (64 MiB).
inline constexpr long long kMaxCommonRoadFileBytes = 64ll << 20;

/// Reads and checks a CommonRoad file. Throws ImportError for an unreadable,
/// oversized or malformed file (the XML error with its line), a missing
/// required element or attribute, a value that is not a finite number, an
/// unsupported element that changes what the ego faces (occupancy-set
/// predictions, circle or polygon obstacle shapes, uncertain obstacle
/// states), references to lanelets that do not exist, and duplicate ids.
Document read_document(const std::string& path);
/// The same from text; `file` labels messages.
Document read_document_text(const std::string& text, const std::string& file);

}  // namespace dtmpc::commonroad
