// 1. Chance-constrained contingency planning: the phantom detection
// (sections.h).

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
/// A chance margin below this counts as an active constraint [m].
constexpr double kBindingMarginM = 0.05;
}  // namespace

void phantom_section(Document& doc, const RunRecord& dt_cleared, const RunRecord& cv_cleared,
                     const RunRecord& dt_persistent, const RunRecord& cv_persistent) {
  doc.section(
      "1. Chance-constrained contingency planning: the phantom detection",
      "Paper Sec. VII-C, Fig. 7. A detection with existence probability 0.5 appears 15 m "
      "ahead in a corridor too narrow to swerve (k = 4). DT-MPC weights the braking and the "
      "driving-on branch by the existence probability; the conventional planner commits to "
      "the defensive branch (the phantom is real).");
  std::string& md = doc.md();
  auto speed_figure = [&](const RunRecord& dt, const RunRecord& cv, const std::string& title,
                          std::optional<double> cleared_at) {
    Figure fig;
    fig.set_title(title)
        .set_x_label("t", "s")
        .set_y_label("v", "m/s")
        .set_legend(plot::LegendPosition::kBottomLeft)
        .set_x_range(0.0, std::max(duration_of(dt), duration_of(cv)));
    for (const RunRecord* r : {&dt, &cv}) {
      Series s;
      speed_over_time(*r, &s.x, &s.y);
      s.label = planner_label(*r);
      s.color = planner_color(*r);
      s.width = 2.0;
      s.dashed = is_conventional(*r);
      fig.add_line(std::move(s));
    }
    if (cleared_at) fig.add_vertical_line(*cleared_at, "phantom cleared");
    return fig;
  };
  std::optional<double> resolved;
  for (const AgentSpec& a : dt_cleared.scenario.agents) {
    if (a.resolved_at_s) resolved = *a.resolved_at_s;
  }
  doc.figure(
      "phantom_cleared_speed.svg",
      speed_figure(dt_cleared, cv_cleared, "phantom_cleared: executed speed", resolved),
      "phantom_cleared speed profiles",
      "Executed speed of DT-MPC and the conventional planner, phantom resolved as not "
      "real" +
          std::string(resolved ? " at t = " + plot::format_number(*resolved, 3) + " s" : "") +
          " (paper Fig. 7a). Scenario `phantom_cleared`; produced by `dtmpc report` "
          "from " +
          run_list({&dt_cleared, &cv_cleared}) + ".");
  doc.figure("phantom_persistent_speed.svg",
             speed_figure(dt_persistent, cv_persistent, "phantom_persistent: executed speed", {}),
             "phantom_persistent speed profiles",
             "Executed speed when the detection's existence is never resolved (paper Fig. 7b). "
             "Scenario `phantom_persistent`; produced by `dtmpc report` from " +
                 run_list({&dt_persistent, &cv_persistent}) + ".");
  Table t({"scenario", "planner", "max decel [m/s²]", "min speed [m/s]", "max |jerk| [m/s³]",
           "final speed [m/s]", "collisions"});
  for (const RunRecord* r : {&dt_cleared, &cv_cleared, &dt_persistent, &cv_persistent}) {
    const RunSummary& s = r->result.summary;
    t.add_row({r->scenario.name, planner_label(*r), fixed(s.max_decel_mps2, 2),
               fixed(s.min_speed_mps, 2), fixed(s.max_abs_jerk_mps3, 1),
               fixed(s.final_speed_mps, 2), std::to_string(s.collisions)});
  }
  md += t.to_markdown() + "\n";
  // The paper's claim (Fig. 7a and 7b) is checked in the claim table
  // (results/claims.h: phantom_comfort_claim, phantom_safety_claim). What
  // binds: the executed acceleration and, per replan, the smallest chance
  // margin of the accepted plan (the Z-plan's follow-drive constraint behind
  // the detection, eq:chance_constraints_braking_delta, on the shared prefix
  // 0..2k that both planners have), with the replans where it is active.
  for (const auto& [dt, cv] :
       {std::pair{&dt_cleared, &cv_cleared}, std::pair{&dt_persistent, &cv_persistent}}) {
    const std::string name = dt->scenario.name;
    Figure accel, margin;
    const double D = std::max(duration_of(*dt), duration_of(*cv));
    accel.set_title(name + ": executed acceleration")
        .set_x_label("t", "s")
        .set_y_label("a", "m/s²")
        .set_x_range(0.0, D)
        .set_legend(plot::LegendPosition::kBottomRight);
    margin.set_title(name + ": smallest chance margin of each accepted plan")
        .set_x_label("t", "s")
        .set_y_label("margin", "m")
        .set_x_range(0.0, D)
        .set_legend(plot::LegendPosition::kTopLeft);
    plot::Band binding{.label = "DT-MPC: a chance constraint active (margin < " +
                                plot::format_number(kBindingMarginM, 3) + " m)",
                       .color = std::string(plot::okabe_ito::kOrange),
                       .opacity = 0.18};
    int binding_replans = 0;
    for (size_t i = 0; i < dt->result.steps.size(); ++i) {
      const PlannerStep& p = dt->result.steps[i];
      const double t0 = p.time_s;
      const double t1 = i + 1 < dt->result.steps.size() ? dt->result.steps[i + 1].time_s : D;
      if (p.solved && p.evaluation.min_chance_margin_m < kBindingMarginM) {
        ++binding_replans;
        binding.x.insert(binding.x.end(), {t0, t1, kNaN});
        binding.lower.insert(binding.lower.end(), {-10.0, -10.0, kNaN});
        binding.upper.insert(binding.upper.end(), {4.0, 4.0, kNaN});
      }
    }
    accel.set_y_range(-10.0, 4.0).add_band(std::move(binding));
    for (const RunRecord* r : {dt, cv}) {
      Series a{.label = planner_label(*r),
               .color = planner_color(*r),
               .width = 2.0,
               .dashed = is_conventional(*r)};
      for (const Tick& t : r->result.ticks) {
        a.x.push_back(t.time_s);
        a.y.push_back(t.accel_mps2);
      }
      accel.add_line(std::move(a));
      Series m{.label = planner_label(*r),
               .color = planner_color(*r),
               .width = 1.5,
               .dashed = is_conventional(*r),
               .markers = true};
      for (const PlannerStep& p : r->result.steps) {
        m.x.push_back(p.time_s);
        m.y.push_back(p.solved ? p.evaluation.min_chance_margin_m : kNaN);
      }
      margin.add_line(std::move(m));
    }
    const std::string runs = run_list({dt, cv});
    doc.figure(name + "_accel.svg", accel, name + " executed acceleration",
               "Executed acceleration of DT-MPC and the conventional planner; shaded: replans of "
               "DT-MPC whose accepted plan has a chance constraint active (" +
                   std::to_string(binding_replans) + " of " +
                   std::to_string(dt->result.steps.size()) + " replans). Scenario `" + name +
                   "`; produced by `dtmpc report` from " + runs + ".");
    doc.figure(name + "_margin.svg", margin, name + " chance margins",
               "Smallest chance margin of each accepted plan (the Z-plan's stop constraints on "
               "the shared prefix 0..2k; here the follow-drive constraint behind the detection, "
               "identical for both planners). DT-MPC's maneuver weights are the detection's "
               "existence probability, 0.5 / 0.5 until the perception resolves it. Scenario `" +
                   name + "`; produced by `dtmpc report` from " + runs + ".");
  }
}

}  // namespace dtmpc::results
