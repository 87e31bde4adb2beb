// 4. Right-of-way intersection with a rule-violating vehicle (sections.h).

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

/// A shaded band over the time intervals [t_i, t_{i+1}) of the steps where
/// `active(step)` holds, spanning [lo, hi].
plot::Band step_band(const RunResult& run, const std::function<bool(const PlannerStep&)>& active,
                     double lo, double hi, const std::string& label, const std::string& color) {
  plot::Band b{.label = label, .color = color, .opacity = 0.18};
  const double end = run.config.loop.duration_s;
  bool open = false;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const double t0 = run.steps[i].time_s;
    const double t1 = i + 1 < run.steps.size() ? run.steps[i + 1].time_s : end;
    if (active(run.steps[i])) {
      if (!open) {
        b.x.push_back(t0);
        b.lower.push_back(lo);
        b.upper.push_back(hi);
      }
      b.x.push_back(t1);
      b.lower.push_back(lo);
      b.upper.push_back(hi);
      open = true;
    } else if (open) {
      b.x.push_back(kNaN);
      b.lower.push_back(kNaN);
      b.upper.push_back(kNaN);
      open = false;
    }
  }
  return b;
}

double yield_weight(const PlannerStep& p) {
  for (const ManeuverBranch& b : p.scene.maneuvers) {
    if (b.name == "yield") return b.weight;
  }
  return 0.0;
}

double crossing_probability(const PlannerStep& p) {
  if (p.decision.crossing_probability.empty()) return kNaN;
  return *std::max_element(p.decision.crossing_probability.begin(),
                           p.decision.crossing_probability.end());
}

}  // namespace

void t_intersection_section(Document& doc, const RunRecord& dt, const RunRecord& cv) {
  doc.section(
      "4. Right-of-way intersection with a rule-violating vehicle",
      "Paper Sec. VII-D. The ego has the right of way; a vehicle on the side road approaches "
      "too fast to stop comfortably at its stop line and brakes at the last moment. The "
      "crossing probability P from F_DT weights the yield branch (w = P) against the go "
      "branch; while P exceeds the threshold the stop constraint before the merge point "
      "(eq:chance_constraints_braking_MP_general) stays active.");
  std::string& md = doc.md();
  const auto active = [](const PlannerStep& p) { return p.scene.yield_stop_s.has_value(); };
  const double D = std::max(duration_of(dt), duration_of(cv));
  const double v_top = std::ceil(std::max(max_speed(dt), max_speed(cv)) + 1.0);
  Figure speed;
  speed.set_title(dt.scenario.name + ": ego speed")
      .set_x_label("t", "s")
      .set_y_label("v", "m/s")
      .set_x_range(0.0, D)
      .set_y_range(0.0, v_top)
      .set_legend(plot::LegendPosition::kBottomLeft);
  speed.add_band(step_band(dt.result, active, 0.0, v_top, "yield constraint active (DT-MPC)",
                           std::string(plot::okabe_ito::kOrange)));
  for (const RunRecord* r : {&dt, &cv}) {
    Series s{.label = planner_label(*r),
             .color = planner_color(*r),
             .width = 2.0,
             .dashed = is_conventional(*r)};
    speed_over_time(*r, &s.x, &s.y);
    speed.add_line(std::move(s));
  }
  Figure weights;
  weights.set_title(dt.scenario.name + ": crossing probability and yield weight (DT-MPC)")
      .set_x_label("t", "s")
      .set_y_label("probability / weight")
      .set_x_range(0.0, D)
      .set_y_range(0.0, 1.05)
      .set_legend(plot::LegendPosition::kTopRight);
  weights.add_band(step_band(dt.result, active, 0.0, 1.05, "yield constraint active",
                             std::string(plot::okabe_ito::kOrange)));
  Series p{.label = "crossing probability P",
           .color = std::string(plot::okabe_ito::kReddishPurple),
           .width = 2.0,
           .markers = true};
  Series w{.label = "weight of the yield branch",
           .color = std::string(plot::okabe_ito::kBluishGreen),
           .width = 2.0,
           .dashed = true};
  int active_steps = 0;
  double first_active = kNaN, last_active = kNaN;
  for (const PlannerStep& step : dt.result.steps) {
    p.x.push_back(step.time_s);
    p.y.push_back(crossing_probability(step));
    w.x.push_back(step.time_s);
    w.y.push_back(yield_weight(step));
    if (active(step)) {
      ++active_steps;
      if (std::isnan(first_active)) first_active = step.time_s;
      last_active = step.time_s;
    }
  }
  weights.add_horizontal_line(dt.result.config.decision.crossing_stop_threshold, "stop threshold",
                              {.color = "#888888"});
  weights.add_line(std::move(p));
  weights.add_line(std::move(w));
  const std::string caption_runs = run_list({&dt, &cv});
  doc.figure("t_intersection_speed.svg", speed, "t_intersection_rule_violation speed",
             "Ego speed of DT-MPC and the conventional planner; shaded: replans of DT-MPC in "
             "which the yield constraint (stop before the merge point) was active. Scenario "
             "`t_intersection_rule_violation`; produced by `dtmpc report` from " +
                 caption_runs + ".");
  doc.figure("t_intersection_weights.svg", weights, "t_intersection_rule_violation weights",
             "Crossing probability P of the side-road vehicle (gaps: no crossing decision, e.g. "
             "after the ego passed the merge point) and the weight of the yield branch per "
             "replan of DT-MPC (0 when the branch is pruned), with the yield constraint shaded. "
             "Scenario `t_intersection_rule_violation`; produced by `dtmpc report` from " +
                 md_code(dt.command) + ".");
  Table t({"planner", "yield active [s]", "max decel [m/s²]", "min speed [m/s]",
           "final speed [m/s]", "min true gap [m]", "collisions"});
  for (const RunRecord* r : {&dt, &cv}) {
    int n = 0;
    for (const PlannerStep& s : r->result.steps) n += active(s) ? 1 : 0;
    const double t_pin = r->result.config.ocp.pinned_steps * r->result.config.ocp.sample_time_s;
    const RunSummary& s = r->result.summary;
    t.add_row({planner_label(*r), fixed(n * t_pin, 1), fixed(s.max_decel_mps2, 2),
               fixed(s.min_speed_mps, 2), fixed(s.final_speed_mps, 2), fixed(s.min_true_gap_m, 2),
               std::to_string(s.collisions)});
  }
  md += t.to_markdown() + "\n";
  if (active_steps == 0) {
    doc.claim(
        "t_intersection_rule_violation: DT-MPC's yield constraint was never active; the "
        "paper keeps it until the oncoming vehicle is seen to yield.");
  } else {
    md += "DT-MPC kept the yield constraint from t = " + fixed(first_active, 1) +
          " s to t = " + fixed(last_active, 1) + " s.\n\n";
  }
}

}  // namespace dtmpc::results
