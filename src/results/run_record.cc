// Loading and running the report's closed-loop runs (run_record.h).

#include "run_record.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "markdown_cells.h"

namespace dtmpc::results {

using plot::format_fixed;

RunRecord Runner::prepare(const RunSpec& spec) const {
  RunRecord r;
  r.spec = spec;
  r.scenario = commonroad::load_any_scenario(spec.scenario, spec.overrides);
  r.realtime_budget_s = r.scenario.config.solver.time_budget_s;
  if (options_.quick && r.scenario.config.loop.duration_s > ReportOptions::kQuickDuration) {
    r.spec.overrides.push_back("loop.duration_s=" +
                               plot::format_number(ReportOptions::kQuickDuration, 6));
  }
  if (options_.time_budget_s > 0.0 && options_.time_budget_s != r.realtime_budget_s) {
    r.spec.overrides.push_back("solver.time_budget_s=" +
                               plot::format_number(options_.time_budget_s, 6));
  }
  if (options_.deterministic && !r.scenario.config.solver.deterministic()) {
    r.spec.overrides.push_back("solver.budget_mode=iterations");
  }
  if (r.spec.overrides.size() != spec.overrides.size()) {
    r.scenario = commonroad::load_any_scenario(spec.scenario, r.spec.overrides);
  }
  r.command = "dtmpc run " + spec.scenario;
  for (const std::string& o : r.spec.overrides) r.command += " --set " + o;
  return r;
}

void Runner::execute(RunRecord& r) {
  ++index_;
  if (progress_) {
    progress_("[" + std::to_string(index_) + "/" + std::to_string(total_) + "] " +
              r.command.substr(std::string("dtmpc run ").size()) + " (" +
              plot::format_number(r.scenario.config.loop.duration_s, 4) + " s simulated) ...");
  }
  const auto t0 = std::chrono::steady_clock::now();
  r.result = run_closed_loop(r.scenario);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The first solve is made before the ego engages and has its own budget
  // (loop.initial_time_budget_s); only the replans count against t_pin.
  for (size_t i = 1; i < r.result.steps.size(); ++i) {
    const PlannerStep& p = r.result.steps[i];
    if (p.summary.wall_time_s + 1e-3 * p.setup_ms > r.realtime_budget_s) ++r.over_realtime_budget;
  }
  if (progress_) {
    const RunSummary& s = r.result.summary;
    std::ostringstream o;
    o << "      done in " << format_fixed(r.wall_time_s, 1) << " s: " << s.replans
      << " replans (median " << format_fixed(s.solve_ms_median, 1) << " ms), " << s.collisions
      << " collisions, " << s.solver_failures << " solver failures";
    progress_(o.str());
  }
}

bool is_conventional(const RunRecord& r) {
  return r.result.config.loop.planner == PlannerKind::kConventional;
}

std::string planner_label(const RunRecord& r) {
  return is_conventional(r) ? "conventional" : "DT-MPC";
}

std::string planner_color(const RunRecord& r) {
  return std::string(is_conventional(r) ? plot::okabe_ito::kBlue : plot::okabe_ito::kVermillion);
}

void speed_over_time(const RunRecord& r, std::vector<double>* t, std::vector<double>* v) {
  t->assign(1, 0.0);
  v->assign(1, r.scenario.ego.speed_mps);
  for (const Tick& k : r.result.ticks) {
    t->push_back(k.time_s);
    v->push_back(k.ego[StateIndex::kV]);
  }
}

double max_speed(const RunRecord& r) {
  double m = r.scenario.ego.speed_mps;
  for (const Tick& k : r.result.ticks) m = std::max(m, k.ego[StateIndex::kV]);
  return m;
}

double duration_of(const RunRecord& r) { return r.result.config.loop.duration_s; }

std::string run_list(const std::vector<const RunRecord*>& runs) {
  std::string s;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (i > 0) s += i + 1 == runs.size() ? " and " : ", ";
    s += md_code(runs[i]->command);
  }
  return s;
}

}  // namespace dtmpc::results
