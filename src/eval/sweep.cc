// The seed sweep (dtmpc/eval/sweep.h).

#include "dtmpc/eval/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/planner/braking_reference.h"
#include "dtmpc/route/mpcc.h"
#include "dtmpc/scenario/config.h"

namespace dtmpc {
namespace {

std::string row(const std::string& name, const SweepCounts& c) {
  char line[320];
  std::snprintf(
      line, sizeof line,
      "| %-30s | %4d | %7d | %10d | %12d | %10d | %4d | %14d | %10d | %9d | %12d | %10d | "
      "%9d | %7.3f | %10d | %11d | %9.3f |\n",
      name.c_str(), c.runs, c.replans, c.infeasible, c.infeasible_near_standstill, c.time_limit,
      c.late, c.deadline_misses(), c.other_failures, c.continued, c.z_plan_ticks,
      c.full_braking_ticks, c.crc_violating, c.crc_max, c.collisions, c.moving_widened,
      c.moving_excess_m);
  return line;
}

}  // namespace

void SweepCounts::add(const SweepCounts& c) {
  runs += c.runs;
  replans += c.replans;
  infeasible += c.infeasible;
  infeasible_near_standstill += c.infeasible_near_standstill;
  time_limit += c.time_limit;
  late += c.late;
  other_failures += c.other_failures;
  max_iterations += c.max_iterations;
  collisions += c.collisions;
  moving_replans += c.moving_replans;
  moving_widened += c.moving_widened;
  moving_excess_m = std::max(moving_excess_m, c.moving_excess_m);
  continued += c.continued;
  z_plan_ticks += c.z_plan_ticks;
  full_braking_ticks += c.full_braking_ticks;
  crc_violating += c.crc_violating;
  crc_max = std::max(crc_max, c.crc_max);
}

std::vector<int> parse_seed_list(const std::string& text) {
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
      throw std::invalid_argument("expected a list of seeds and ranges like 1-20,31, got \"" +
                                  text + "\"");
    }
  }
  if (seeds.empty()) throw std::invalid_argument("no seed given");
  return seeds;
}

SweepCounts count_sweep_run(const RunResult& run, const Scenario& scenario) {
  const OcpOptions& o = run.config.ocp;
  const Route& route = *scenario.route(scenario.ego.route).route;
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  const int first_hard = 2 * o.pinned_steps + kSweepSoftContouringStagesAfterSafety + 1;
  SweepCounts c;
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
      if (s.summary.status == SolveStatus::kMaxIterations) ++c.max_iterations;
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

nlohmann::json sweep_counts_json(const SweepCounts& c) {
  return {{"runs", c.runs},
          {"replans", c.replans},
          {"infeasible", c.infeasible},
          {"infeasible_near_standstill", c.infeasible_near_standstill},
          {"time_limit", c.time_limit},
          {"late", c.late},
          {"deadline_misses", c.deadline_misses()},
          {"other_failures", c.other_failures},
          {"max_iterations", c.max_iterations},
          {"rejected", c.rejected()},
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

std::string sweep_table_markdown(const std::vector<std::string>& scenarios,
                                 const std::vector<SweepCounts>& per_scenario,
                                 const SweepCounts& total) {
  if (scenarios.size() != per_scenario.size()) {
    throw std::invalid_argument("sweep_table_markdown: one count per scenario expected");
  }
  std::string out =
      "| scenario                       | runs | replans | infeasible | infeasible v<1 | time "
      "limit | late | deadline misses | other fail | continued | Z-plan ticks | full brake | crc "
      "plans | crc max | collisions | moving wide | excess m |\n"
      "| :----------------------------- | ---: | ------: | ---------: | -----------: | "
      "---------: | ---: | -------------: | ---------: | --------: | -----------: | ---------: | "
      "--------: | ------: | ---------: | ----------: | -------: |\n";
  for (size_t k = 0; k < scenarios.size(); ++k) out += row(scenarios[k], per_scenario[k]);
  out += row("all", total);
  out +=
      "\ninfeasible v<1: of them with a measured speed below 1 m/s; deadline misses = time "
      "limit + late; continued: rejected replans whose previous plan continued (re-checked "
      "against the replan's perception); Z-plan ticks: ticks executed from the fallback, full "
      "brake: of them at the Z-plan's full deceleration; crc plans: committed plans violating a "
      "g_crc row by more than 1e-3, crc max: the largest such violation (1 - D); moving wide: "
      "accepted replans at >= 1 m/s whose hard contouring bounds "
      "were widened; excess m: the largest amount by which a planned state of those replans "
      "exceeds the configured contouring bounds on the hard rows (0: within).\n";
  return out;
}

std::string sweep_comparison_markdown(const std::vector<nlohmann::json>& sweeps) {
  std::string out =
      "| backend     | sigma m | iteration budget | runs | replans | rejected | time limit | max "
      "iter | infeasible | other fail | continued | Z-plan ticks | full brake | collisions |\n"
      "| :---------- | ------: | ---------------: | ---: | ------: | -------: | ---------: | "
      "-------: | ---------: | ---------: | --------: | -----------: | ---------: | ---------: |\n";
  for (size_t i = 0; i < sweeps.size(); ++i) {
    const nlohmann::json& d = sweeps[i];
    std::string key;
    try {
      auto get = [&](const nlohmann::json& j, const char* k) -> const nlohmann::json& {
        key = k;
        return j.at(k);
      };
      const nlohmann::json& all = get(get(d, "totals"), "all");
      auto n = [&](const char* k) { return get(all, k).get<int>(); };
      const int budget = get(d, "iteration_budget").get<int>();
      const int max_it = get(d, "max_iterations").get<int>();
      const std::string budget_text =
          budget == 0 ? std::string("wall clock")
                      : std::to_string(std::min(budget, max_it)) + (budget >= max_it ? "*" : "");
      char line[400];
      std::snprintf(line, sizeof line,
                    "| %-11s | %7.2f | %16s | %4d | %7d | %8d | %10d | %8d | %10d | %10d | %9d | "
                    "%12d | %10d | %10d |\n",
                    get(d, "backend").get<std::string>().c_str(),
                    get(d, "sigma_position_m").get<double>(), budget_text.c_str(), n("runs"),
                    n("replans"), n("rejected"), n("time_limit"), n("max_iterations"),
                    n("infeasible"), n("other_failures"), n("continued"), n("z_plan_ticks"),
                    n("full_braking_ticks"), n("collisions"));
      out += line;
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("sweep document " + std::to_string(i) + ": key \"" + key +
                                  "\" missing or of the wrong type (" + e.what() + ")");
    }
  }
  out +=
      "\nsigma m: sensor.sigma_position_m; iteration budget: iterations per warm replan, "
      "floor(time_budget_s * the backend's iterations_per_s), * where solver.max_iterations is "
      "the smaller (stopping there is max iter, a failure, not time limit); rejected: replans not "
      "accepted (time limit + late + infeasible + other fail; max iter is part of other fail); "
      "continued: rejected replans whose previous plan continued; Z-plan ticks: ticks executed "
      "from the fallback, full brake: of them at the Z-plan's full deceleration.\n";
  return out;
}

SweepResult run_sweep(const std::vector<std::string>& scenarios, const std::vector<int>& seeds,
                      const std::vector<std::string>& overrides, const SweepProgress& progress) {
  // Every scenario loads before the first run starts: a typo fails at once.
  for (const std::string& name : scenarios) commonroad::load_any_scenario(name, overrides);
  SweepResult out;
  out.json = {{"seeds", seeds}, {"overrides", overrides}};
  if (!scenarios.empty()) {
    const RunConfig& config = commonroad::load_any_scenario(scenarios.front(), overrides).config;
    const SolverOptions solve = solve_options(config);
    out.json["backend"] = config.loop.solver;
    out.json["budget_mode"] = std::string(to_string(solve.budget_mode));
    out.json["time_budget_s"] = solve.time_budget_s;
    out.json["iterations_per_s"] = solve.iterations_per_s;
    out.json["iteration_budget"] = solve.iteration_budget();
    out.json["max_iterations"] = solve.max_iterations;
    out.json["sigma_position_m"] = config.sensor.sigma_position_m;
  }
  out.json["runs"] = nlohmann::json::array();
  out.per_scenario.resize(scenarios.size());
  const int n_runs = static_cast<int>(scenarios.size() * seeds.size());
  int done = 0;
  for (size_t k = 0; k < scenarios.size(); ++k) {
    for (const int seed : seeds) {
      std::vector<std::string> o = overrides;
      o.push_back("sensor.seed=" + std::to_string(seed));
      const Scenario scenario = commonroad::load_any_scenario(scenarios[k], o);
      const RunResult run = run_closed_loop(scenario);
      const SweepCounts c = count_sweep_run(run, scenario);
      out.per_scenario[k].add(c);
      nlohmann::json r = sweep_counts_json(c);
      r["scenario"] = scenarios[k];
      r["seed"] = seed;
      out.json["runs"].push_back(r);
      ++done;
      if (progress) progress(done, n_runs, scenarios[k], seed, c);
    }
    out.total.add(out.per_scenario[k]);
  }
  nlohmann::json totals = nlohmann::json::object();
  for (size_t k = 0; k < scenarios.size(); ++k) {
    totals[scenarios[k]] = sweep_counts_json(out.per_scenario[k]);
  }
  totals["all"] = sweep_counts_json(out.total);
  out.json["totals"] = totals;
  return out;
}

}  // namespace dtmpc
