#include "run_options.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc::cli {

void add_run_options(ArgParser& p) {
  p.option("planner", "dt|conventional",
           "planner: decision-theoretic (M branches) or conventional (M = 1)");
  p.option("model", "MODEL",
           "planner vehicle model: point_mass, kinematic, linear_kinematic, dynamic");
  p.option("sim-model", "MODEL", "vehicle model of the simulated ego (default: the planner's)");
  std::string backends;
  for (const BackendInfo& b : solver_backends()) {
    backends += "\n        " + b.name + ": " + b.description +
                (b.available ? "" : " (not available: " + b.unavailable_reason + ")");
  }
  p.option("solver", "NAME", "solver backend (solvers/backend_registry.h):" + backends);
  p.repeated("set", "KEY=VALUE",
             "override a configuration value, e.g. --set sensor.range_m=30 (keys as in "
             "scenarios/defaults.json)");
}

std::vector<std::string> run_option_overrides(const ArgParser& p) {
  std::vector<std::string> overrides = p.all("set");
  if (auto v = p.maybe("planner")) overrides.push_back("loop.planner=\"" + *v + "\"");
  if (auto v = p.maybe("model")) overrides.push_back("loop.planner_model=\"" + *v + "\"");
  if (auto v = p.maybe("sim-model")) overrides.push_back("loop.sim_model=\"" + *v + "\"");
  if (auto v = p.maybe("solver")) overrides.push_back("loop.solver=\"" + *v + "\"");
  return overrides;
}

Scenario load_configured_scenario(const ArgParser& p, const std::string& fallback) {
  const std::vector<std::string> overrides = run_option_overrides(p);
  const std::string name = p.maybe("SCENARIO").value_or(fallback);
  // The CommonRoad options are read (and checked) only for a CommonRoad file.
  if (!commonroad::is_commonroad_file(name)) return commonroad::load_any_scenario(name, overrides);
  Scenario s = commonroad::load_any_scenario(name, overrides, commonroad_import_options(p));
  for (const std::string& w : s.commonroad->import_warnings) std::cerr << "warning: " << w << "\n";
  return s;
}

void add_commonroad_options(ArgParser& p) {
  p.option("planning-problem", "ID",
           "CommonRoad file: the planning problem to solve (default: the first in the file)");
  p.option("existence-probability", "P",
           "CommonRoad file: existence probability the perception reports for every obstacle, "
           "in [0, 1]",
           "1");
  p.option("default-speed-limit", "MPS",
           "CommonRoad file: speed limit of routes without a maximum-speed sign [m/s] (default: "
           "the larger of 13.89 and the ego's initial speed)");
}

commonroad::ImportOptions commonroad_import_options(const ArgParser& p) {
  commonroad::ImportOptions o;
  o.planning_problem_id = p.maybe("planning-problem");
  if (p.maybe("existence-probability"))
    o.existence_probability = p.get_double("existence-probability");
  if (p.maybe("default-speed-limit"))
    o.default_speed_limit_mps = p.get_double("default-speed-limit");
  return o;
}

std::string budget_description(const SolverOptions& o) {
  std::ostringstream out;
  if (o.deterministic()) {
    const int budget = o.iteration_budget();
    if (budget < o.max_iterations) {
      out << budget << " iterations (standing for " << o.time_budget_s << " s at "
          << o.iterations_per_s << " iterations/s; deterministic)";
    } else {
      out << o.max_iterations << " iterations (max_iterations; " << o.time_budget_s << " s at "
          << o.iterations_per_s << " iterations/s would allow " << budget << "; deterministic)";
    }
  } else {
    out << o.time_budget_s << " s wall-clock";
  }
  return out.str();
}

void print_summary(std::ostream& out, const RunSummary& s) {
  // A value with its unit; a value that does not exist (no agent, no solved
  // replan: +inf) is "n/a" without a unit.
  auto f = [](double v, int prec = 2, const char* unit = "") {
    if (!std::isfinite(v)) return std::string("n/a");
    std::ostringstream o;
    o << std::fixed << std::setprecision(prec) << v << unit;
    return o.str();
  };
  out << "  collisions            " << s.collisions << (s.collisions > 0 ? "   <-- COLLISION" : "")
      << "\n"
      << "  min clearance         " << f(s.min_clearance_m, 2, " m")
      << " (circle-ellipse, planned)\n"
      << "  min true gap          " << f(s.min_true_gap_m, 2, " m") << " (to real agents)\n"
      << "  min chance margin     " << f(s.min_chance_margin_m, 2, " m") << " (Z-plan "
      << f(s.min_z_plan_margin_m, 2, " m") << ")\n"
      << "  max deceleration      " << f(s.max_decel_mps2) << " m/s^2\n"
      << "  jerk max / rms        " << f(s.max_abs_jerk_mps3) << " / " << f(s.rms_jerk_mps3)
      << " m/s^3\n"
      << "  speed min / final     " << f(s.min_speed_mps) << " / " << f(s.final_speed_mps)
      << " m/s\n"
      << "  distance travelled    " << f(s.distance_travelled_m, 1) << " m\n"
      << "  replans               " << s.replans << " (solve ms median " << f(s.solve_ms_median, 1)
      << ", p95 " << f(s.solve_ms_p95, 1) << ", max " << f(s.solve_ms_max, 1)
      << "; iterations median " << f(s.iterations_median, 0) << ")\n"
      << "  deadline misses       " << s.deadline_misses << " (solver stopped at the budget "
      << s.time_limit_replans << ", plan too late " << s.late_replans << ")\n"
      << "  solver failures       " << s.solver_failures << " (infeasible " << s.infeasible_replans
      << "), fallback ticks " << s.fallback_steps << "\n"
      << "  previous plan kept    " << s.continued_replans
      << " replans (re-checked continuation after a rejected solve)\n";
  if (s.goal_reached) {
    out << "  goal reached          " << (*s.goal_reached ? "yes" : "no") << " (" << s.goal_note
        << ")\n";
  }
  if (!s.commonroad_collision_note.empty()) {
    out << "  CommonRoad collision-free "
        << (s.commonroad_collision_free ? (*s.commonroad_collision_free ? "yes" : "no")
                                        : "not judged")
        << " (" << s.commonroad_collision_note << ")\n";
  }
}

}  // namespace dtmpc::cli
