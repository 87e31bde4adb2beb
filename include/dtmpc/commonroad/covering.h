#pragma once
// CommonRoad shapes in the planner's object model. dtmpc's planner sees an
// object as a rectangle (an agent's length x width at a pose) whose
// occupancy ellipse (eq:collision_ellipse, ocp/scene.h) has the semi-axes
// sqrt(2) L / 2 and sqrt(2) W / 2: the smallest ellipse of that aspect
// through the rectangle's corners. A CommonRoad obstacle is one or several
// such rectangles ("boxes") covering its shape. A moving obstacle is one box
// per primitive (cover_moving(): a rectangle itself, a circle its square, a
// polygon its bounding rectangle), the planner's model of a vehicle; a static
// one is covered by the rules of cover_region():
//   - a rectangle: itself;
//   - a circle of radius r: the square of side 2 r around it (its ellipse is
//     the circle of radius sqrt(2) r: (sqrt(2) - 1) r = 0.41 r of clearance);
//   - a polygon: its minimum-area bounding rectangle when that is at most
//     kMaxPieceM long; a longer polygon at most 2 * kStripDepthM wide is cut
//     across its length into slices of at most kStripLengthM, each the
//     bounding rectangle of the polygon's part in it; a larger one is covered
//     along its boundary by strips kStripDepthM deep on the inside of every
//     edge, at most kStripLengthM long (its interior is left out: an ego that
//     is outside must cross a strip to reach it);
//   - a shape group: each primitive so.
// What a box costs in clearance: its ellipse reaches (sqrt(2) - 1) W / 2 =
// 0.21 W beyond the middle of its long sides and 0.21 L beyond the middle of
// its ends; a polygon's box adds whatever of the box the polygon does not
// fill. The CommonRoad judge (commonroad/judge.h) uses the exact shapes.

#include <vector>

#include <Eigen/Core>

#include "dtmpc/commonroad/occupancy.h"

namespace dtmpc::commonroad {

/// Longest polygon covered by a single box [m] (a long passenger car).
inline constexpr double kMaxPieceM = 6.0;
/// Longest slice or boundary strip [m].
inline constexpr double kStripLengthM = 4.0;
/// Depth of a boundary strip [m].
inline constexpr double kStripDepthM = 1.0;

/// An oriented rectangle: centre, heading of its length axis, full sizes.
struct Box {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
};

struct Cover {
  std::vector<Box> boxes;
  /// The boxes cover the boundary only (the strips of a large polygon).
  bool boundary_only = false;
  /// Largest distance [m] by which a box's occupancy ellipse reaches beyond
  /// the region: max over the boxes of (sqrt(2) - 1) max(L, W) / 2 plus the
  /// part of the box outside the region (a bound, for the warning).
  double max_excess_m = 0.0;
};

/// The minimum-area rectangle around `points` (over the directions of their
/// convex hull's edges); its heading is along its longer side.
Box bounding_box(const std::vector<Eigen::Vector2d>& points);

/// Boxes covering `region` by the rules above.
Cover cover_region(const Region& region);

/// The one box of a moving obstacle's primitive: a rectangle itself, a
/// circle's square, a polygon's minimum-area bounding rectangle.
Cover cover_moving(const Region& region);

/// The excess of the ellipse of a length x width box beyond the box itself
/// (sqrt(2) - 1) max(L, W) / 2 [m].
double ellipse_excess_m(double length_m, double width_m);

}  // namespace dtmpc::commonroad
