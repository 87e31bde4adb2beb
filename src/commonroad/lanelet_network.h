#pragma once
// The lanelet network of a CommonRoad document as a graph: which lanelets
// contain a point, lanelet paths (successors and lane changes to same-
// direction neighbours) and the centerline of a path, from which the
// importer builds dtmpc routes.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/commonroad/document.h"

namespace dtmpc::commonroad {

/// One lanelet of a path and how it is entered from the previous one.
struct PathStep {
  enum class Via { kStart, kSuccessor, kLaneChange };
  std::string lanelet;
  Via via = Via::kStart;
  /// kLaneChange: where along the lanelet section the change begins, as a
  /// fraction of its centerline length in [0, 1].
  double change_at = 0.0;
};
using LaneletPath = std::vector<PathStep>;

/// The shortest-path search's tie break between paths with as many lane
/// changes and as long: a lane change costs this fraction of the length
/// driven before it, so the earliest change wins.
inline constexpr double kLaneChangeTieBreak = 1e-6;
/// Length over which a route blends from one lane's centerline to the
/// neighbour's [m] (less where the lanelet is shorter).
inline constexpr double kLaneChangeLength = 40.0;
/// Longest segment of a route centerline [m].
inline constexpr double kMaxVertexSpacing = 2.0;

class LaneletNetwork {
 public:
  /// Keeps a reference to `doc`. Infers the same-direction neighbours the
  /// file leaves out: lanelets A and B where A's right bound is B's left bound
  /// (every vertex of the shorter within 5 cm of the other, driven the same
  /// way) and neither names a neighbour on that side (inferred()).
  explicit LaneletNetwork(const Document& doc);

  const Lanelet& lanelet(const std::string& id) const { return doc_.lanelets.at(id); }

  /// The same-direction neighbours of a lanelet: the file's, else inferred.
  std::optional<std::string> adjacent_left(const std::string& id) const;
  std::optional<std::string> adjacent_right(const std::string& id) const;
  /// The inferred pairs (left lanelet, right lanelet), for the warnings.
  const std::vector<std::pair<std::string, std::string>>& inferred() const { return inferred_; }

  /// Lanelets whose polygon contains `p` (boundary included) and, when
  /// `heading_rad` is given, whose direction there is within 90 degrees of
  /// it; in file order.
  std::vector<std::string> containing(const Eigen::Vector2d& p,
                                      std::optional<double> heading_rad = std::nullopt) const;

  /// The direction [rad] of the lanelet's centerline at the foot of the
  /// perpendicular from `p`.
  double direction_at(const std::string& lanelet, const Eigen::Vector2d& p) const;

  /// The lanelet whose centerline passes closest to `p`, and that distance.
  std::pair<std::string, double> nearest(const Eigen::Vector2d& p) const;

  /// Fraction in [0, 1] of the centerline length of `lanelet` at the foot of
  /// the perpendicular from `p`.
  double fraction_along(const std::string& lanelet, const Eigen::Vector2d& p) const;

  /// The path from `from` to one of `targets` with the fewest lane changes
  /// (to same-direction neighbours), then the shortest driven length (as
  /// CommonRoad's route planner chooses it); nullopt when none is reachable.
  /// A path to `from` itself is that one lanelet.
  std::optional<LaneletPath> shortest_path(const std::string& from,
                                           const std::vector<std::string>& targets) const;

  /// The successor to follow from `lanelet` without a goal: the straight one
  /// of an intersection's incoming, else the first listed; nullopt at a dead end.
  std::optional<std::string> straight_successor(const std::string& lanelet) const;

  /// The centerline of `path`, starting at the beginning of its first
  /// lanelet; lane changes blend over kLaneChangeLength from their change_at.
  /// Consecutive points closer than 1 mm are merged; segments longer than
  /// kMaxVertexSpacing are subdivided evenly (the route's spline through
  /// uneven knots, e.g. 70 m next to 4 m on a straight, would swing off the
  /// lane between them).
  std::vector<Eigen::Vector2d> centerline(const LaneletPath& path) const;

  /// Mean half width of the lanelets of `path` [m].
  double half_width(const LaneletPath& path) const;
  /// The smallest of the lanelets' mean half widths along `path` [m].
  double narrowest_half_width(const LaneletPath& path) const;

 private:
  const Document& doc_;
  std::map<std::string, std::string> left_, right_;  // inferred
  std::vector<std::pair<std::string, std::string>> inferred_;
};

}  // namespace dtmpc::commonroad
