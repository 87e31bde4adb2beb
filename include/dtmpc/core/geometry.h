#pragma once
// 2-D geometry for the simulator: line of sight against occluder polygons and
// collision checks between oriented rectangles. Units: m, rad.

#include <array>
#include <vector>

#include <Eigen/Core>

namespace dtmpc {

using Polygon = std::vector<Eigen::Vector2d>;

/// Whether segments [a, b] and [c, d] intersect (touching counts).
bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c, const Eigen::Vector2d& d);
/// Whether p lies strictly inside the polygon (even-odd rule).
bool point_in_polygon(const Eigen::Vector2d& p, const Polygon& polygon);
/// Whether the sight line from `from` to `to` is free of every polygon (it
/// crosses no edge and `to` is not inside one).
bool line_of_sight(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                   const std::vector<Polygon>& occluders);

/// An oriented rectangle: centre, heading of its length axis, full sizes.
struct OrientedBox {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  double length_m = 4.5;
  double width_m = 1.8;
  std::array<Eigen::Vector2d, 4> corners() const;
};
/// Whether two oriented rectangles overlap (separating-axis test).
bool boxes_overlap(const OrientedBox& a, const OrientedBox& b);
/// Euclidean distance between two oriented rectangles (0 when they overlap).
double box_distance(const OrientedBox& a, const OrientedBox& b);

}  // namespace dtmpc
