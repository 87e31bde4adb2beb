#pragma once
// Where a CommonRoad obstacle is, as commonroad-io computes it
// (Obstacle.occupancy_at_time, geometry/shape.py) and commonroad_dc's
// collision checker tests it: the obstacle's shape placed at a state, the
// enclosing rectangle of an uncertain state, an occupancy set's region; and
// the 2-D tests on such regions (overlap with touching counting as overlap,
// distance, containment in the lanelet network's union). Units: m, rad.
//
// Placement (Shape.rotate_translate_local of commonroad-io) at a state's
// position p and orientation psi:
//   - rectangle: centre c + p (the centre offset is not turned by psi),
//     orientation o + psi;
//   - circle: centre c + p;
//   - polygon: its vertices turned by psi about the polygon's area centroid,
//     then moved by p;
//   - a shape group: each primitive so.
// An uncertain state (position a region, orientation an interval) occupies
// the rectangle of commonroad-io's occupancy_shape_from_state (M. Althoff
// and J. M. Dolan, "Online verification of automated road vehicles using
// reachability analysis", T-RO 2014, Section IV.C): centred on the region's
// centre, turned by the interval's midpoint psi_d, of length
//   l_s + l_v + |(1 - cos dl) l_v - sin dl w_v|
// and width
//   w_s + w_v + |(1 - cos dw) w_v - sin dw l_v|,
// with l_v x w_v the bounding box of the obstacle's shape, l_s x w_s that of
// the position region turned by -psi_d, dl = min(dpsi, atan(w_v / l_v)),
// dw = min(dpsi, atan(l_v / w_v)) and dpsi half the orientation interval.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/commonroad/document.h"

namespace dtmpc::commonroad {

/// A placed primitive: a polygon (a rectangle's four corners, or a
/// polygon's vertices; simple, convex or not) or a circle.
struct Region {
  enum class Kind { kPolygon, kCircle };
  Kind kind = Kind::kPolygon;
  std::vector<Eigen::Vector2d> vertices;             ///< kPolygon
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< kCircle
  double radius_m = 0.0;                             ///< kCircle
};
/// The union of its regions.
using Regions = std::vector<Region>;

/// The four corners of a length x width rectangle centred at `center`, its
/// length axis turned by `orientation_rad`, counter-clockwise.
std::vector<Eigen::Vector2d> rectangle_corners(double length_m, double width_m,
                                               const Eigen::Vector2d& center,
                                               double orientation_rad);

/// The area centroid of a simple polygon.
Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& vertices);

/// One primitive as a region, where the file puts it (no placement): the
/// frame of a goal position or an occupancy.
Region region_of(const ShapePart& part);
Regions regions_of(const Shape& shape);

/// `shape` placed at position `p` and orientation `psi` (rotate_translate_local).
Regions placed(const Shape& shape, const Eigen::Vector2d& p, double psi);

/// The occupancy of `state` for an obstacle of shape `shape`: placed() for an
/// exact state, the enclosing rectangle above for an uncertain one. Throws
/// std::invalid_argument for an uncertain state of a shape group (which
/// read_document() refuses).
Regions state_occupancy(const Shape& shape, const ObstacleState& state);

/// Where `o` is at CommonRoad time step `t`, as commonroad_dc's collision
/// checker has it: a static obstacle at every time step at its initial
/// state; a dynamic one from its initial time step to its last trajectory
/// state or occupancy, and nowhere outside that (nullopt). Between two
/// trajectory states that skip time steps the earlier state holds.
std::optional<Regions> occupancy_at(const Obstacle& o, int t);

/// Whether the regions overlap; touching counts.
bool regions_overlap(const Region& a, const Region& b);
bool regions_overlap(const Regions& a, const Regions& b);
/// Euclidean distance between the regions (0 when they overlap).
double region_distance(const Region& a, const Region& b);
double region_distance(const Regions& a, const Regions& b);

/// Area of `polygon` (convex, either orientation) not covered by the union
/// of the convex `pieces` [m^2], computed exactly by subtracting each piece
/// in turn (convex differences). Pieces whose bounding box misses the
/// polygon's are skipped.
double uncovered_area(const std::vector<Eigen::Vector2d>& polygon,
                      const std::vector<std::vector<Eigen::Vector2d>>& pieces);

}  // namespace dtmpc::commonroad
