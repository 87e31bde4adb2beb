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
  // The paper's claim (Fig. 7a and 7b): DT-MPC reacts more comfortably than
  // the conventional planner, i.e. brakes less and keeps more speed.
  auto check = [&doc](const RunRecord& dt, const RunRecord& cv, const char* figure) {
    const RunSummary& d = dt.result.summary;
    const RunSummary& c = cv.result.summary;
    if (!(d.max_decel_mps2 < c.max_decel_mps2)) {
      doc.claim(dt.scenario.name + ": DT-MPC's max deceleration (" + fixed(d.max_decel_mps2, 2) +
                " m/s²) is not below the conventional planner's (" + fixed(c.max_decel_mps2, 2) +
                " m/s²); the paper's " + figure + " shows DT-MPC braking less.");
    }
    if (!(d.min_speed_mps > c.min_speed_mps)) {
      doc.claim(dt.scenario.name + ": DT-MPC's minimum speed (" + fixed(d.min_speed_mps, 2) +
                " m/s) is not above the conventional planner's (" + fixed(c.min_speed_mps, 2) +
                " m/s); the paper's " + figure + " shows DT-MPC keeping more speed.");
    }
  };
  check(dt_cleared, cv_cleared, "Fig. 7a");
  check(dt_persistent, cv_persistent, "Fig. 7b");
}

}  // namespace dtmpc::results
