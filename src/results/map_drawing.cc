// Map figures of the report (map_drawing.h).

#include "map_drawing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"

namespace dtmpc::results {

using plot::Figure;
using plot::Point;

namespace {

/// The corner of `view` whose legend-sized box (42 % x 38 % of the view)
/// covers the fewest of `occupied` (ties: top left, top right, bottom right,
/// bottom left).
plot::LegendPosition emptiest_corner(const std::vector<Point>& occupied, const Extent& view) {
  using plot::LegendPosition;
  const double w = 0.42 * (view.xmax - view.xmin), h = 0.38 * (view.ymax - view.ymin);
  struct Candidate {
    LegendPosition position;
    double x0, y0;
  };
  const Candidate corners[] = {{LegendPosition::kTopLeft, view.xmin, view.ymax - h},
                               {LegendPosition::kTopRight, view.xmax - w, view.ymax - h},
                               {LegendPosition::kBottomRight, view.xmax - w, view.ymin},
                               {LegendPosition::kBottomLeft, view.xmin, view.ymin}};
  LegendPosition best = LegendPosition::kTopLeft;
  int best_count = std::numeric_limits<int>::max();
  for (const Candidate& c : corners) {
    int count = 0;
    for (const Point& p : occupied) {
      if (p.x >= c.x0 && p.x <= c.x0 + w && p.y >= c.y0 && p.y <= c.y0 + h) ++count;
    }
    if (count < best_count) {
      best_count = count;
      best = c.position;
    }
  }
  return best;
}

}  // namespace

std::vector<Point> box_polygon(const OrientedBox& box) {
  std::vector<Point> p;
  for (const Eigen::Vector2d& c : box.corners()) p.push_back({c.x(), c.y()});
  return p;
}

OrientedBox agent_box(const Scenario& sc, const AgentSpec& a) {
  const Route& route = *sc.route(a.route).route;
  const Eigen::Vector2d c = route.frenet_to_cartesian(a.s_m, a.d_m);
  return {c, route.heading(a.s_m), a.length_m, a.width_m};
}

int map_height(const Extent& e, int width) {
  const double w = std::max(1e-6, e.xmax - e.xmin), h = std::max(1e-6, e.ymax - e.ymin);
  const double px = 90.0 + (width - 120.0) * h / w;
  return static_cast<int>(std::clamp(px, 260.0, 760.0));
}

/// The corner of `view` whose legend-sized box (42 % x 38 % of the view)
/// covers the fewest of `occupied` (ties: top left, top right, bottom right,

void place_legend(Figure& fig, const std::vector<Point>& occupied, int width, int height) {
  const plot::PlotLayout layout = fig.layout(width, height);
  Extent view;
  view.add(layout.x.min, layout.y.min);
  view.add(layout.x.max, layout.y.max);
  fig.set_legend(emptiest_corner(occupied, view));
}

Extent draw_road_and_obstacles(Figure& fig, const Scenario& sc, const RunConfig& cfg,
                               const GroupColors& colors, bool legend,
                               std::vector<Point>* occupied) {
  const Route& route = *sc.route(sc.ego.route).route;
  const double w = cfg.ocp.corridor_half_width_m;
  std::vector<Point> band;
  std::vector<double> cx, cy;
  const double len = route.length();
  const int n = std::max(2, static_cast<int>(std::ceil(len / 0.5)));
  for (int i = 0; i <= n; ++i) {
    const double s = len * i / n;
    const Eigen::Vector2d p = route.frenet_to_cartesian(s, 0.0);
    cx.push_back(p.x());
    cy.push_back(p.y());
    const Eigen::Vector2d l = route.frenet_to_cartesian(s, w);
    band.push_back({l.x(), l.y()});
  }
  for (int i = n; i >= 0; --i) {
    const Eigen::Vector2d r = route.frenet_to_cartesian(len * i / n, -w);
    band.push_back({r.x(), r.y()});
  }
  Extent extent;
  for (const Point& p : band) extent.add(p.x, p.y);
  for (double sv = 0.0; sv <= len; sv += 1.0) {
    for (double d = -w; d <= w + 1e-9; d += 1.0) {
      const Eigen::Vector2d q = route.frenet_to_cartesian(sv, d);
      occupied->push_back({q.x(), q.y()});
    }
  }
  fig.add_polygon(band, {.fill = "#EEEEEE",
                         .stroke = "#BBBBBB",
                         .label = legend ? "corridor (±" + plot::format_number(w, 3) + " m)" : ""});
  fig.add_line({.label = legend ? "centreline" : "",
                .x = cx,
                .y = cy,
                .color = "#C8C8C8",
                .width = 1.0,
                .dashed = true});
  std::set<std::string> in_legend;
  for (const AgentSpec& a : sc.agents) {
    const std::string g = a.group.empty() ? a.id : a.group;
    const std::string color = colors.group(g);
    const std::string key = g + (a.real ? "+" : "-");
    const bool first = legend && in_legend.insert(key).second;
    fig.add_polygon(box_polygon(agent_box(sc, a)),
                    {.fill = color,
                     .stroke = color,
                     .opacity = a.real ? 0.85 : 0.15,
                     .stroke_width = 1.5,
                     .dashed = !a.real,
                     .label = first ? g + (a.real ? " (real)" : " (not real)") : ""});
    const OrientedBox box = agent_box(sc, a);
    occupied->push_back({box.centre.x(), box.centre.y()});
    fig.add_text(box.centre.x(), box.centre.y(), a.id,
                 {.color = "#444444", .size_px = 10.0, .dx_px = 6.0, .dy_px = -6.0});
  }
  return extent;
}

void executed_path(const RunRecord& r, std::vector<double>* x, std::vector<double>* y,
                   double until_s) {
  const Route& route = *r.scenario.route(r.scenario.ego.route).route;
  const Eigen::Vector2d p0 = route.frenet_to_cartesian(r.scenario.ego.s_m, r.scenario.ego.d_m);
  x->assign(1, p0.x());
  y->assign(1, p0.y());
  for (const Tick& k : r.result.ticks) {
    if (k.time_s > until_s + 1e-9) break;
    x->push_back(k.ego[StateIndex::kX]);
    y->push_back(k.ego[StateIndex::kY]);
  }
}

/// Index of the solved step nearest to `t` among those with the most branches

}  // namespace dtmpc::results
