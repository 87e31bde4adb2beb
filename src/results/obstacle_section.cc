// 2. Postponing decisions: maps of two uncertain obstacle groups with the
// plan branches (sections.h).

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

namespace {

/// Index of the solved step nearest to `t` among those with the most branches
/// (so the snapshot shows diverging branches when there are any).
std::optional<size_t> snapshot_step(const RunResult& run, double t) {
  int most = 0;
  for (const PlannerStep& p : run.steps) {
    if (p.solved) most = std::max(most, p.plan.num_branches());
  }
  std::optional<size_t> best;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const PlannerStep& p = run.steps[i];
    if (!p.solved || p.plan.num_branches() != most) continue;
    if (!best || std::abs(p.time_s - t) < std::abs(run.steps[*best].time_s - t)) best = i;
  }
  return best;
}

}  // namespace

void obstacle_section(Document& doc, const RunRecord& r, const std::string& paper_ref) {
  const Scenario& sc = r.scenario;
  const RunConfig& cfg = r.result.config;
  const GroupColors colors(sc);
  const int k = cfg.ocp.pinned_steps;
  std::string& md = doc.md();
  md += "### " + sc.name + "\n\n";
  std::vector<double> px, py;
  executed_path(r, &px, &py);
  {
    Figure fig;
    fig.set_title(sc.name + ": executed path")
        .set_x_label("x", "m")
        .set_y_label("y", "m")
        .set_equal_aspect(true);
    std::vector<Point> occupied;
    const Extent extent = draw_road_and_obstacles(fig, sc, cfg, colors, true, &occupied);
    fig.add_line({.label = "executed path (" + planner_label(r) + ")",
                  .x = px,
                  .y = py,
                  .color = std::string(plot::okabe_ito::kBlack),
                  .width = 1.5});
    place_legend(fig, occupied, 720, map_height(extent));
    doc.figure(sc.name + "_map.svg", fig, sc.name + " map",
               "Scenario `" + sc.name + "` (" + paper_ref +
                   "): corridor, obstacles in their group colours (filled: real, dashed "
                   "outline: not real; the perception reports every obstacle with existence "
                   "0.5) and the executed path over " +
                   plot::format_number(duration_of(r), 4) + " s. Produced by `dtmpc report` from " +
                   md_code(r.command) + ".",
               720, map_height(extent));
  }
  // Three replan instants: early, middle, late in the run.
  const double D = duration_of(r);
  const std::vector<std::pair<const char*, double>> instants = {
      {"early", 0.1 * D}, {"middle", 0.35 * D}, {"late", 0.6 * D}};
  int panel = 0;
  double largest_gap = 0.0;
  std::set<size_t> used;
  for (const auto& [when, t_target] : instants) {
    const std::optional<size_t> idx = snapshot_step(r.result, t_target);
    if (!idx || !used.insert(*idx).second) continue;
    const PlannerStep& step = r.result.steps[*idx];
    const Plan& plan = step.plan;
    const int N = plan.layout.num_steps;
    const int prefix_end = std::min(2 * k, N);
    Figure fig;
    fig.set_title(sc.name + ": plan at t = " + format_fixed(step.time_s, 1) + " s (" + when + ")")
        .set_x_label("x", "m")
        .set_y_label("y", "m")
        .set_equal_aspect(true);
    std::vector<Point> occupied;
    Extent e;
    for (int m = 0; m < plan.num_branches(); ++m) {
      for (int i = 0; i <= N; ++i)
        e.add(plan.state(m, i)[StateIndex::kX], plan.state(m, i)[StateIndex::kY]);
    }
    const double pad = 6.0;
    e.add(e.xmin - pad, e.ymin - pad);
    e.add(e.xmax + pad, e.ymax + pad);
    fig.set_x_range(e.xmin, e.xmax).set_y_range(e.ymin, e.ymax);
    draw_road_and_obstacles(fig, sc, cfg, colors, false, &occupied);
    const double* x0 = plan.state(0, 0);
    fig.add_polygon(box_polygon({{x0[StateIndex::kX], x0[StateIndex::kY]},
                                 x0[StateIndex::kPsi],
                                 cfg.ocp.vehicle.length_m,
                                 cfg.ocp.vehicle.width_m}),
                    {.fill = "none", .stroke = "#000000", .stroke_width = 1.5, .label = "ego"});
    std::vector<double> past_x, past_y;
    executed_path(r, &past_x, &past_y, step.time_s);
    fig.add_line(
        {.label = "executed so far", .x = past_x, .y = past_y, .color = "#777777", .width = 1.0});
    std::ostringstream weights;
    std::vector<Eigen::Vector2d> ends;
    for (int m = 0; m < plan.num_branches(); ++m) {
      const std::string name =
          m < static_cast<int>(plan.maneuver_names.size()) ? plan.maneuver_names[m] : "branch";
      const double w = m < static_cast<int>(plan.weights.size()) ? plan.weights[m] : kNaN;
      Series s{.label = "branch " + name + " (w = " + format_fixed(w, 2) + ")",
               .color = colors.branch(name),
               .width = 2.0};
      for (int i = prefix_end; i <= N; ++i) {
        s.x.push_back(plan.state(m, i)[StateIndex::kX]);
        s.y.push_back(plan.state(m, i)[StateIndex::kY]);
      }
      ends.emplace_back(s.x.back(), s.y.back());
      for (size_t i = 0; i < s.x.size(); ++i) occupied.push_back({s.x[i], s.y[i]});
      fig.add_line(std::move(s));
      weights << (m > 0 ? ", " : "") << name << " " << format_fixed(w, 2);
    }
    Series prefix{.label = "shared prefix 0..2k",
                  .color = std::string(plot::okabe_ito::kBlack),
                  .width = 3.5,
                  .markers = true};
    for (int i = 0; i <= prefix_end; ++i) {
      prefix.x.push_back(plan.state(0, i)[StateIndex::kX]);
      prefix.y.push_back(plan.state(0, i)[StateIndex::kY]);
    }
    fig.add_line(std::move(prefix));
    // Z-plan: full braking from support point 2k.
    if (!step.z_plan.path.empty()) {
      Series z{.label = "Z-plan (full braking from 2k)",
               .color = std::string(plot::okabe_ito::kReddishPurple),
               .width = 2.5};
      for (const Eigen::Vector2d& p : step.z_plan.path) {
        z.x.push_back(p.x());
        z.y.push_back(p.y());
      }
      fig.add_line(std::move(z));
    }
    double spread = 0.0;
    for (size_t a = 0; a < ends.size(); ++a) {
      for (size_t b = a + 1; b < ends.size(); ++b)
        spread = std::max(spread, (ends[a] - ends[b]).norm());
    }
    // Largest branch divergence over the horizon, and where the plan leaves the shared prefix.
    double max_gap = 0.0;
    for (int i = 0; i <= N; ++i) {
      for (int a = 0; a < plan.num_branches(); ++a) {
        for (int b = a + 1; b < plan.num_branches(); ++b) {
          const double dx = plan.state(a, i)[StateIndex::kX] - plan.state(b, i)[StateIndex::kX];
          const double dy = plan.state(a, i)[StateIndex::kY] - plan.state(b, i)[StateIndex::kY];
          max_gap = std::max(max_gap, std::hypot(dx, dy));
        }
      }
    }
    ++panel;
    place_legend(fig, occupied, 720, map_height(e));
    doc.figure(sc.name + "_plan_" + std::to_string(panel) + ".svg", fig,
               sc.name + " plan at t = " + format_fixed(step.time_s, 1) + " s",
               "Scenario `" + sc.name + "`, replan at t = " + format_fixed(step.time_s, 1) +
                   " s (" + when +
                   "): the shared prefix (support points 0..2k, k = " + std::to_string(k) +
                   ", thick black with markers) and the " + std::to_string(plan.num_branches()) +
                   " maneuver branches in the colour of the group they consider (weights " +
                   weights.str() + "); branch end points " + fixed(spread, 1) +
                   " m apart, largest gap between branches " + fixed(max_gap, 1) +
                   " m. Purple: the Z-plan (full braking) from support point 2k; grey: the path "
                   "executed so far. Produced by `dtmpc report` from " +
                   md_code(r.command) + ".",
               720, map_height(e));
    if (plan.num_branches() < 2) {
      doc.claim(sc.name + ": the plan at t = " + format_fixed(step.time_s, 1) +
                " s has a single branch (expected one per obstacle group).");
    }
    largest_gap = std::max(largest_gap, max_gap);
  }
  if (panel == 0) doc.note(sc.name + ": no solved replan to show.");
  if (panel > 0 && largest_gap < 0.05) {
    doc.claim(sc.name +
              ": the plan branches do not diverge at any of the shown instants "
              "(largest gap " +
              fixed(largest_gap, 2) +
              " m); the paper's appendix figures show "
              "them diverging after the shared prefix.");
  }
}

}  // namespace dtmpc::results
