// 3. Limited field of view at a yield intersection (sections.h).

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/plot/table.h"

#include "map_drawing.h"
#include "markdown_cells.h"
#include "sections.h"

namespace dtmpc::results {

void fov_section(Document& doc, const std::vector<const RunRecord*>& runs,
                 const std::vector<double>& ranges) {
  doc.section(
      "3. Limited field of view at a yield intersection",
      "Paper Sec. VII-A, Fig. 8. The ego learns of the intersection when its merge point comes "
      "into sensor range and must then be able to stop before it while the crossing road is "
      "hidden by the buildings. The path axis is the position along the ego route relative to "
      "the merge point (the intersection centre is 0).");
  std::string& md = doc.md();
  const Scenario& sc = runs.front()->scenario;
  double merge = 0.0;
  for (const IntersectionSpec& x : sc.intersections) {
    if (x.kind == IntersectionSpec::Kind::kYield) {
      merge = x.ego_merge_s_m;
      break;
    }
  }
  Figure speed;
  speed.set_title(sc.name + ": speed over path position")
      .set_x_label("s − s_MP", "m")
      .set_y_label("v", "m/s")
      .set_legend(plot::LegendPosition::kBottomLeft);
  Figure map;
  map.set_title(sc.name + ": map")
      .set_x_label("x", "m")
      .set_y_label("y", "m")
      .set_equal_aspect(true);
  Extent extent;
  std::vector<Point> occupied;
  bool first_building = true;
  for (const OccluderSpec& o : sc.occluders) {
    std::vector<Point> p;
    Extent box;
    for (const Eigen::Vector2d& v : o.polygon) {
      p.push_back({v.x(), v.y()});
      extent.add(v.x(), v.y());
      box.add(v.x(), v.y());
    }
    // Points covering the building (its bounding box) for the legend placement.
    for (double x = box.xmin; x <= box.xmax; x += 2.0) {
      for (double y = box.ymin; y <= box.ymax; y += 2.0) occupied.push_back({x, y});
    }
    map.add_polygon(p, {.fill = "#D9D9D9",
                        .stroke = "#7F7F7F",
                        .label = first_building ? "building (occluder)" : ""});
    first_building = false;
  }
  for (const RouteSpec& rs : sc.routes) {
    Series s{.label = "route " + rs.id, .color = "#AAAAAA", .width = 1.0, .dashed = true};
    for (const Eigen::Vector2d& v : rs.route->vertices()) {
      s.x.push_back(v.x());
      s.y.push_back(v.y());
      extent.add(v.x(), v.y());
      occupied.push_back({v.x(), v.y()});
    }
    map.add_line(std::move(s));
  }
  Table t({"sensor range [m]", "yield first active at s − s_MP [m]", "max decel [m/s²]",
           "min speed [m/s]", "speed at s_MP [m/s]", "peak speed after s_MP [m/s]",
           "at s − s_MP [m]", "collisions"});
  std::vector<double> decels;
  std::vector<double> first_seen;
  bool marker_in_legend = false;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    const std::string color(plot::palette_color(i));
    const std::string label = plot::format_number(ranges[i], 4) + " m";
    Series s{.label = label, .color = color, .width = 2.0};
    s.x.push_back(r.scenario.ego.s_m - merge);
    s.y.push_back(r.scenario.ego.speed_mps);
    double v_at_mp = kNaN, peak = -1.0, peak_at = kNaN;
    double prev_x = s.x.back(), prev_v = s.y.back();
    for (const Tick& k : r.result.ticks) {
      const double x = k.s_m - merge;
      const double v = k.ego[StateIndex::kV];
      if (prev_x < 0.0 && x >= 0.0) {
        v_at_mp = prev_v + (v - prev_v) * (0.0 - prev_x) / std::max(1e-9, x - prev_x);
      }
      if (x >= 0.0 && v > peak) {
        peak = v;
        peak_at = x;
      }
      s.x.push_back(x);
      s.y.push_back(v);
      prev_x = x;
      prev_v = v;
    }
    speed.add_line(std::move(s));
    // Where the yield constraint (the intersection) first became active.
    double first = kNaN;
    for (const PlannerStep& p : r.result.steps) {
      if (p.scene.yield_stop_s && !p.x0.empty()) {
        const double s0 = p.x0.back();
        first = s0 - merge;
        speed.add_line({.label = marker_in_legend ? "" : "yield constraint first active",
                        .x = {first},
                        .y = {p.x0[StateIndex::kV]},
                        .color = std::string(plot::okabe_ito::kBlack),
                        .width = 1.0,
                        .markers = true});
        const Eigen::Vector2d at =
            r.scenario.route(r.scenario.ego.route).route->frenet_to_cartesian(s0, 0.0);
        map.add_circle(at.x(), at.y(), 1.5, {.fill = color, .stroke = "#000000"});
        marker_in_legend = true;
        break;
      }
    }
    first_seen.push_back(first);
    std::vector<double> px, py;
    executed_path(r, &px, &py);
    map.add_line({.label = "path, range " + label, .x = px, .y = py, .color = color, .width = 2.0});
    const RunSummary& sum = r.result.summary;
    decels.push_back(sum.max_decel_mps2);
    t.add_row({plot::format_number(ranges[i], 4), fixed(first, 1), fixed(sum.max_decel_mps2, 2),
               fixed(sum.min_speed_mps, 2), fixed(v_at_mp, 2), peak >= 0.0 ? fixed(peak, 2) : "—",
               fixed(peak_at, 1), std::to_string(sum.collisions)});
  }
  speed.add_vertical_line(0.0, "intersection centre");
  const Eigen::Vector2d mp = sc.route(sc.ego.route).route->frenet_to_cartesian(merge, 0.0);
  map.add_circle(
      mp.x(), mp.y(), 1.0,
      {.fill = "#FFFFFF", .stroke = "#000000", .stroke_width = 2.0, .label = "merge point"});
  doc.figure("limited_fov_speed.svg", speed, "limited_fov_intersection speed over path",
             "Executed speed over the path position relative to the merge point for four "
             "sensor ranges (paper Fig. 8, right); dots: where the yield constraint first became "
             "active. All runs cover the same time (" +
                 plot::format_number(duration_of(*runs.front()), 4) +
                 " s). Scenario `limited_fov_intersection`; produced by `dtmpc report` from " +
                 run_list(runs) + ".");
  place_legend(map, occupied, 720, map_height(extent));
  doc.figure("limited_fov_map.svg", map, "limited_fov_intersection map",
             "Map of `limited_fov_intersection` (paper Fig. 8, left): buildings, routes, the "
             "executed paths for each sensor range and where each run's yield constraint became "
             "active (filled dots); the white dot is the merge point. Same runs as the previous "
             "figure.",
             720, map_height(extent));
  md += t.to_markdown() + "\n";
  for (size_t i = 1; i < decels.size(); ++i) {
    if (decels[i] > decels[i - 1] + 0.05) {
      doc.claim(
          "limited_fov_intersection: max deceleration does not fall with the sensor "
          "range (" +
          plot::format_number(ranges[i - 1], 4) + " m: " + fixed(decels[i - 1], 2) + " m/s², " +
          plot::format_number(ranges[i], 4) + " m: " + fixed(decels[i], 2) +
          " m/s²); the paper reports harsher braking for shorter ranges.");
      break;
    }
  }
  for (size_t i = 0; i < first_seen.size(); ++i) {
    if (std::isnan(first_seen[i]) && runs[i]->result.ticks.size() > 0 &&
        runs[i]->result.ticks.back().s_m > merge) {
      doc.claim("limited_fov_intersection, range " + plot::format_number(ranges[i], 4) +
                " m: the ego passed the merge point without the yield constraint ever active.");
    }
  }
}

}  // namespace dtmpc::results
