#pragma once
// Map figures of the report: the corridor of the ego route with its
// centreline, the obstacles in the colour of their hypothesis group (filled:
// real, dashed outline: not real), executed paths, equal-aspect sizes and a
// legend placed in the emptiest corner. Coordinates are map metres.

#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dtmpc/core/geometry.h"
#include "dtmpc/plot/figure.h"
#include "dtmpc/scenario/scenario.h"

#include "run_record.h"

namespace dtmpc::results {

/// Colours of the hypothesis groups (sorted by name) and of the branches.
class GroupColors {
 public:
  explicit GroupColors(const Scenario& sc) {
    std::set<std::string> groups;
    for (const AgentSpec& a : sc.agents) groups.insert(a.group.empty() ? a.id : a.group);
    size_t i = 0;
    for (const std::string& g : groups) colors_[g] = std::string(plot::palette_color(i++));
  }
  std::string group(const std::string& g) const {
    auto it = colors_.find(g);
    return it == colors_.end() ? "#555555" : it->second;
  }
  /// A branch named after a group gets its colour; "no_<g>" a grey, others black.
  std::string branch(const std::string& name) const {
    auto it = colors_.find(name);
    if (it != colors_.end()) return it->second;
    if (name.starts_with("no_")) return "#888888";
    return std::string(plot::okabe_ito::kBlack);
  }

 private:
  std::map<std::string, std::string> colors_;
};

/// The corners of `box` as a polygon.
std::vector<plot::Point> box_polygon(const OrientedBox& box);

/// The agent's footprint at its initial position.
OrientedBox agent_box(const Scenario& sc, const AgentSpec& a);

/// An axis-aligned bounding box of map points.
struct Extent {
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -std::numeric_limits<double>::infinity();
  double ymin = std::numeric_limits<double>::infinity();
  double ymax = -std::numeric_limits<double>::infinity();
  void add(double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
};

/// Pixel height of an equal-aspect map `width` pixels wide showing `e`, so
/// that little of the figure is empty (the axes' margins are about 120 px
/// across and 90 px down).
int map_height(const Extent& e, int width = 720);

/// Puts the legend of `fig` (rendered at width x height) into the corner of
/// its axes where it hides the fewest `occupied` points (a legend-sized box
/// of 42 % x 38 % of the view; ties: top left, top right, bottom right,
/// bottom left).
void place_legend(plot::Figure& fig, const std::vector<plot::Point>& occupied, int width,
                  int height);

/// Road (corridor band and centreline) of the ego route and the obstacles
/// (labelled with their ids); returns the extent of the corridor and adds
/// points covering the corridor and the obstacles to `occupied`.
Extent draw_road_and_obstacles(plot::Figure& fig, const Scenario& sc, const RunConfig& cfg,
                               const GroupColors& colors, bool legend,
                               std::vector<plot::Point>* occupied);

/// The executed ego positions from t = 0 up to `until_s`.
void executed_path(const RunRecord& r, std::vector<double>* x, std::vector<double>* y,
                   double until_s = std::numeric_limits<double>::infinity());

}  // namespace dtmpc::results
