#pragma once
// A CommonRoad scenario file (XML, formats 2018b and 2020a; the 2020a
// schema is XML_commonRoad_XSD.xsd of the CommonRoad project) read into
// plain data as CommonRoad's reference reader (commonroad-io's
// file_reader_xml) reads it: the lanelet network, traffic signs, obstacles
// with their shapes, recorded trajectories or occupancy sets, and the
// planning problems. Parsed with tinyxml2.
//
// The format version is read once from the header (commonRoadVersion) and
// the reader branches on it only where the formats differ:
//   - 2018b: a lanelet's <speedLimit> (m/s) becomes a maximum-speed sign of
//     that lanelet (as commonroad-io does), so both formats reach the model
//     the same way; obstacles are <obstacle> elements whose <role> (static |
//     dynamic) says which kind they are.
//   - 2020a: <staticObstacle> / <dynamicObstacle>, traffic signs and lights,
//     intersections, environment obstacles.
// An element of the other format is an unknown element (an error); any other
// version is refused, as commonroad-io refuses it.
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
  /// Made by the reader from a 2018b lanelet's <speedLimit> (id
  /// "speedLimit:<lanelet id>"), not an element of the file.
  bool from_speed_limit = false;
};

struct Interval {
  double lo = 0.0, hi = 0.0;
  double mid() const { return 0.5 * (lo + hi); }
};

/// One geometric primitive of a CommonRoad shape, as given in the file: a
/// rectangle (length along, width across its orientation, centred at
/// `center`), a circle (radius, centre) or a polygon (its vertices; a closing
/// vertex equal to the first is dropped).
struct ShapePart {
  enum class Kind { kRectangle, kCircle, kPolygon };
  Kind kind = Kind::kRectangle;
  int line = 0;
  double length_m = 0.0, width_m = 0.0;  ///< kRectangle
  double radius_m = 0.0;                 ///< kCircle
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double orientation_rad = 0.0;           ///< kRectangle
  std::vector<Eigen::Vector2d> vertices;  ///< kPolygon, >= 3
};
/// A shape: one part, or several (a shapeGroup: the element holding more
/// than one primitive), occupying their union.
using Shape = std::vector<ShapePart>;

/// One obstacle state: time step, position of the shape's reference point,
/// orientation, velocity along it. An uncertain state (position given as a
/// region, orientation or velocity as an interval) keeps the region and the
/// intervals; `position` is then the region's centre and `orientation_rad`
/// and `velocity_mps` the intervals' midpoints (the reference commonroad-io
/// uses for its occupancy).
struct ObstacleState {
  int time_step = 0;
  int line = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double orientation_rad = 0.0;
  double velocity_mps = 0.0;
  std::optional<Shape> position_region;  ///< one rectangle, circle or polygon
  std::optional<Interval> orientation_interval;
  std::optional<Interval> velocity_interval;
  bool uncertain() const { return position_region || orientation_interval; }
};

/// One element of an occupancy set: the region the obstacle occupies during
/// the (integer, closed) time steps.
struct Occupancy {
  int line = 0;
  int first_step = 0, last_step = 0;
  Shape shape;
};

struct Obstacle {
  std::string id;
  int line = 0;
  bool dynamic = false;  ///< 2020a: a <dynamicObstacle>; 2018b: <role>dynamic</role>
  std::string type;      ///< e.g. "car", "parkedVehicle", "roadBoundary"
  /// In the obstacle's frame: placed at a state's position and orientation
  /// as commonroad-io places it (commonroad/occupancy.h).
  Shape shape;
  ObstacleState initial;
  std::vector<ObstacleState> trajectory;  ///< dynamic obstacles; after `initial`
  std::vector<Occupancy> occupancies;     ///< a dynamic obstacle's occupancy set
};

struct GoalState {
  int line = 0;
  std::optional<Interval> time_steps;  ///< integer time steps, closed
  std::optional<Interval> velocity_mps;
  std::optional<Interval> orientation_rad;
  /// The position's primitives (rectangles, circles, polygons; several are a
  /// shape group: the goal is their union).
  Shape shape;
  std::vector<std::string> lanelets;  ///< position given as lanelet refs
  int position_line = 0;
  bool has_position() const { return !shape.empty() || !lanelets.empty(); }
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
  std::string version;  ///< "2018b" or "2020a"
  int version_line = 0;
  double time_step_s = 0.1;
  std::map<std::string, Lanelet> lanelets;
  std::vector<std::string> lanelet_order;  ///< ids in file order
  std::map<std::string, TrafficSign> signs;
  std::map<std::string, int> traffic_lights;  ///< id -> line
  std::vector<Incoming> incomings;
  std::vector<Obstacle> obstacles;
  /// Possibly none (a map without a task): import_document() refuses that.
  std::vector<PlanningProblem> planning_problems;
  int root_line = 0;
  std::vector<Warning> warnings;
};

/// Largest file read_document() accepts [bytes] (64 MiB).
inline constexpr long long kMaxCommonRoadFileBytes = 64ll << 20;

/// Reads and checks a CommonRoad file. Throws ImportError for an unreadable,
/// oversized or malformed file (the XML error with its line), a format
/// version other than 2018b and 2020a, an element the file's format does not
/// have, a missing required element or attribute, a value that is not a
/// finite number, an element that would change what the ego faces and that
/// dtmpc cannot represent (an obstacle state at an uncertain time, an
/// uncertain position given as a shape group), references to lanelets that
/// do not exist, and duplicate ids.
Document read_document(const std::string& path);
/// The same from text; `file` labels messages.
Document read_document_text(const std::string& text, const std::string& file);

}  // namespace dtmpc::commonroad
