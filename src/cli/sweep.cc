// dtmpc sweep — the same scenarios over many measurement-noise seeds, one run
// at a time, with counts of the replans that failed and why (infeasible, at
// or near standstill, stopped at the budget, too late), what the loop executed
// instead (the previous plan's continuation, the Z-plan), the committed plans
// that violate g_crc, and a check that the plans of the moving vehicle meet
// the configured contouring bounds.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/planner/braking_reference.h"
#include "dtmpc/route/mpcc.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "args.h"
#include "commands.h"
#include "run_options.h"

namespace dtmpc::cli {
namespace {

/// Hard contouring rows start after support point 2k + this
/// (internal::kSoftContouringStagesAfterSafety of src/ocp/ocp_builder_impl.h).
constexpr int kSoftContouringStagesAfterSafety = 5;

struct Counts {
  int runs = 0;
  int replans = 0;
  int infeasible = 0;
  int infeasible_near_standstill = 0;
  int time_limit = 0;
  int late = 0;
  int other_failures = 0;
  int collisions = 0;
  int moving_replans = 0;
  int moving_widened = 0;        ///< accepted moving replans whose g_cnt bounds were widened
  double moving_excess_m = 0.0;  ///< largest excess over the configured bounds, hard rows, moving
  int continued = 0;             ///< rejected replans whose previous plan continued
  int z_plan_ticks = 0;          ///< ticks executed from the Z-plan
  int full_braking_ticks = 0;    ///< of them at the Z-plan's full deceleration
  int crc_violating = 0;         ///< committed plans violating a g_crc row (> 1e-3)
  double crc_max = 0.0;          ///< the largest g_crc violation of a committed plan (1 - D)

  void add(const Counts& c) {
    continued += c.continued;
    z_plan_ticks += c.z_plan_ticks;
    full_braking_ticks += c.full_braking_ticks;
    crc_violating += c.crc_violating;
    crc_max = std::max(crc_max, c.crc_max);
    runs += c.runs;
    replans += c.replans;
    infeasible += c.infeasible;
    infeasible_near_standstill += c.infeasible_near_standstill;
    time_limit += c.time_limit;
    late += c.late;
    other_failures += c.other_failures;
    collisions += c.collisions;
    moving_replans += c.moving_replans;
    moving_widened += c.moving_widened;
    moving_excess_m = std::max(moving_excess_m, c.moving_excess_m);
  }
};

std::vector<int> parse_seeds(const std::string& text) {
  std::vector<int> seeds;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    const std::size_t dash = item.find('-');
    try {
      const int lo = std::stoi(item.substr(0, dash));
      const int hi = dash == std::string::npos ? lo : std::stoi(item.substr(dash + 1));
      if (lo < 0 || hi < lo || hi - lo > 10000) throw std::invalid_argument("range");
      for (int s = lo; s <= hi; ++s) seeds.push_back(s);
    } catch (const std::exception&) {
      throw UsageError("--seeds: expected a list of seeds and ranges like 1-20,31, got \"" + text +
                       "\"");
    }
  }
  if (seeds.empty()) throw UsageError("--seeds: no seed given");
  return seeds;
}

std::vector<std::string> parse_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

Counts count(const RunResult& run, const Scenario& scenario) {
  const OcpOptions& o = run.config.ocp;
  const Route& route = *scenario.route(scenario.ego.route).route;
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  const int first_hard = 2 * o.pinned_steps + kSoftContouringStagesAfterSafety + 1;
  Counts c;
  c.runs = 1;
  c.replans = run.summary.replans;
  c.collisions = run.summary.collisions;
  c.continued = run.summary.continued_replans;
  for (const Tick& t : run.ticks) {
    if (!t.fallback) continue;
    ++c.z_plan_ticks;
    if (t.accel_mps2 <= -o.ego_stop.decel_mps2 + 1e-9) ++c.full_braking_ticks;
  }
  for (const PlannerStep& s : run.steps) {
    if (!s.committed()) continue;
    const double crc = s.evaluation.max_violation[static_cast<int>(ConstraintFamily::kCollision)];
    if (crc > 1e-3) ++c.crc_violating;
    c.crc_max = std::max(c.crc_max, crc);
  }
  for (const PlannerStep& s : run.steps) {
    const bool near_standstill = s.x0[StateIndex::kV] < kNearStandstillMps;
    if (s.summary.status == SolveStatus::kInfeasible) {
      ++c.infeasible;
      if (near_standstill) ++c.infeasible_near_standstill;
    }
    if (s.summary.status == SolveStatus::kTimeLimit) {
      ++c.time_limit;
    } else if (s.deadline_missed) {
      ++c.late;
    } else if (!s.solved && s.summary.status != SolveStatus::kInfeasible) {
      ++c.other_failures;
    }
    if (near_standstill || !s.solved) continue;
    ++c.moving_replans;
    bool widened = false;
    for (int i = first_hard; i < static_cast<int>(s.scene.reference_contouring.size()); ++i) {
      const auto& e = s.scene.reference_contouring[i];
      widened =
          widened ||
          widened_contouring_bounds(o.corridor_half_width_m, e[0])[1] != o.corridor_half_width_m ||
          widened_contouring_bounds(o.corridor_half_width_m, e[0])[0] != -o.corridor_half_width_m ||
          widened_contouring_bounds(o.max_lag_m, e[1])[1] != o.max_lag_m ||
          widened_contouring_bounds(o.max_lag_m, e[1])[0] != -o.max_lag_m;
    }
    if (widened) ++c.moving_widened;
    for (int m = 0; m < s.plan.num_branches(); ++m) {
      for (int i = first_hard; i <= s.plan.layout.num_steps; ++i) {
        const double* x = s.plan.state(m, i);
        const ContouringErrors<double> e = mpcc_errors(x[StateIndex::kX], x[StateIndex::kY],
                                                       route.reference_point(x[StateIndex::s(nx)]));
        c.moving_excess_m =
            std::max({c.moving_excess_m, std::abs(e.e_lon) - o.corridor_half_width_m,
                      std::abs(e.e_lat) - o.max_lag_m});
      }
    }
  }
  return c;
}

nlohmann::json counts_json(const Counts& c) {
  return {{"runs", c.runs},
          {"replans", c.replans},
          {"infeasible", c.infeasible},
          {"infeasible_near_standstill", c.infeasible_near_standstill},
          {"time_limit", c.time_limit},
          {"late", c.late},
          {"deadline_misses", c.time_limit + c.late},
          {"other_failures", c.other_failures},
          {"collisions", c.collisions},
          {"moving_replans", c.moving_replans},
          {"moving_widened", c.moving_widened},
          {"moving_max_excess_m", c.moving_excess_m},
          {"continued", c.continued},
          {"z_plan_ticks", c.z_plan_ticks},
          {"full_braking_ticks", c.full_braking_ticks},
          {"crc_violating_plans", c.crc_violating},
          {"crc_max_violation", c.crc_max}};
}

void print_row(std::ostream& out, const std::string& name, const Counts& c) {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "| %-30s | %4d | %7d | %10d | %12d | %10d | %4d | %14d | %10d | %9d | %12d | %10d | "
      "%9d | %7.3f | %10d | %11d | %8.3f |\n",
      name.c_str(), c.runs, c.replans, c.infeasible, c.infeasible_near_standstill, c.time_limit,
      c.late, c.time_limit + c.late, c.other_failures, c.continued, c.z_plan_ticks,
      c.full_braking_ticks, c.crc_violating, c.crc_max, c.collisions, c.moving_widened,
      c.moving_excess_m);
  out << line;
}

}  // namespace

int sweep_command(int argc, char** argv, int first) {
  ArgParser p("sweep",
              "Run scenarios over measurement-noise seeds (sensor.seed), one run at a time, and\n"
              "count per scenario the replans that Ipopt (or the chosen backend) ended as\n"
              "infeasible (in total and near standstill, measured speed < 1 m/s), that stopped\n"
              "at their budget (time limit), that finished too late (wall-clock mode only) and\n"
              "that failed otherwise; for the accepted replans of the moving vehicle, how many\n"
              "had their contouring bounds widened (planner/braking_reference.h) and the\n"
              "largest excess of a planned state over the configured bounds on the hard rows.\n"
              "The budget is measured in iterations unless --wall-clock is given, so the\n"
              "counts reproduce on any machine and under any load.");
  p.option("seeds", "LIST", "seeds and ranges, e.g. 1-20 or 3,5,11-13", "1-20");
  p.option("scenarios", "LIST",
           "comma-separated scenario names or paths (default: every scenario of the scenario "
           "directory)");
  add_run_options(p);
  p.flag("wall-clock", "keep the wall-clock budget (results then depend on the machine's load)");
  p.option("json", "FILE", "also write every run's counts and the totals to FILE (atomically)");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;

  const std::vector<int> seeds = parse_seeds(p.get("seeds"));
  std::vector<std::string> scenarios =
      p.has("scenarios") ? parse_list(p.get("scenarios")) : list_scenarios(scenario_directory());
  if (scenarios.empty()) throw UsageError("--scenarios: no scenario given");
  std::vector<std::string> overrides = p.all("set");
  if (auto v = p.maybe("planner")) overrides.push_back("loop.planner=\"" + *v + "\"");
  if (auto v = p.maybe("model")) overrides.push_back("loop.planner_model=\"" + *v + "\"");
  if (auto v = p.maybe("sim-model")) overrides.push_back("loop.sim_model=\"" + *v + "\"");
  if (auto v = p.maybe("solver")) overrides.push_back("loop.solver=\"" + *v + "\"");
  if (!p.has("wall-clock")) overrides.insert(overrides.begin(), "solver.budget_mode=iterations");
  // Every scenario loads before the first run starts: a typo fails at once.
  for (const std::string& name : scenarios) commonroad::load_any_scenario(name, overrides);

  const bool quiet = p.has("quiet");
  nlohmann::json doc = {
      {"seeds", seeds}, {"overrides", overrides}, {"runs", nlohmann::json::array()}};
  std::vector<Counts> per_scenario(scenarios.size());
  Counts total;
  const int n_runs = static_cast<int>(scenarios.size() * seeds.size());
  int done = 0;
  for (size_t k = 0; k < scenarios.size(); ++k) {
    for (const int seed : seeds) {
      std::vector<std::string> o = overrides;
      o.push_back("sensor.seed=" + std::to_string(seed));
      const Scenario scenario = commonroad::load_any_scenario(scenarios[k], o);
      const RunResult run = run_closed_loop(scenario);
      const Counts c = count(run, scenario);
      per_scenario[k].add(c);
      nlohmann::json r = counts_json(c);
      r["scenario"] = scenarios[k];
      r["seed"] = seed;
      doc["runs"].push_back(r);
      ++done;
      if (!quiet) {
        std::fprintf(
            stderr, "  [%3d/%d] %s seed %d: %d replans, %d infeasible, %d deadline misses\n", done,
            n_runs, scenarios[k].c_str(), seed, c.replans, c.infeasible, c.time_limit + c.late);
      }
    }
    total.add(per_scenario[k]);
  }

  const Scenario reference = commonroad::load_any_scenario(scenarios.front(), overrides);
  std::cout << "dtmpc sweep: " << scenarios.size() << " scenarios x " << seeds.size() << " seeds ("
            << p.get("seeds") << "), budget per replan "
            << budget_description(reference.config.solver) << "\n\n"
            << "| scenario                       | runs | replans | infeasible | infeasible "
               "v<1 | time limit | late | deadline misses | other fail | continued | Z-plan "
               "ticks | full brake | crc plans | crc max | collisions | moving wide | excess m "
               "|\n"
            << "| :----------------------------- | ---: | ------: | ---------: | -----------: | "
               "---------: | ---: | -------------: | ---------: | --------: | -----------: | "
               "---------: | --------: | ------: | ---------: | ----------: | -------: |\n";
  for (size_t k = 0; k < scenarios.size(); ++k) print_row(std::cout, scenarios[k], per_scenario[k]);
  print_row(std::cout, "all", total);
  std::cout
      << "\ninfeasible v<1: of them with a measured speed below 1 m/s; deadline misses = time "
         "limit + late; continued: rejected replans whose previous plan continued (re-checked "
         "against the replan's perception); Z-plan ticks: ticks executed from the fallback, full "
         "brake: of them at the Z-plan's full deceleration; crc plans: committed plans violating "
         "a g_crc row by more than 1e-3, crc max: the largest such violation (1 - D); moving "
         "wide: accepted replans at >= 1 m/s whose hard contouring "
         "bounds were widened; excess m: the largest amount by which a planned state of "
         "those replans exceeds the configured contouring bounds on the hard rows (0: "
         "within).\n";
  if (const auto out = p.maybe("json")) {
    nlohmann::json totals = nlohmann::json::object();
    for (size_t k = 0; k < scenarios.size(); ++k)
      totals[scenarios[k]] = counts_json(per_scenario[k]);
    totals["all"] = counts_json(total);
    doc["totals"] = totals;
    write_file_atomically(*out, doc.dump(1) + "\n");
    std::cout << "counts written to " << *out << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
