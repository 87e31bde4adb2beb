#include "dtmpc/eval/bench.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/core/percentile.h"
#include "dtmpc/plot/table.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {
namespace {

/// Parked cars along both road edges (outside the corridor), real and
/// certain: they enter J_coll and g_crc of every replan.
void add_parked_cars(Scenario* sc, int n) {
  const RouteSpec& r = sc->route(sc->ego.route);
  const double start = sc->ego.s_m + 15.0;
  const double span = std::max(10.0, r.route->length() - start - 10.0);
  for (int i = 0; i < n; ++i) {
    AgentSpec a;
    a.id = "parked_" + std::to_string(i);
    a.route = r.id;
    a.s_m = start + span * (i + 0.5) / n;
    a.d_m = (i % 2 == 0 ? 1.0 : -1.0) * (sc->config.ocp.corridor_half_width_m + 2.5);
    a.speed_mps = 0.0;
    a.behavior.kind = AgentBehavior::Kind::kStatic;
    sc->agents.push_back(a);
  }
}

}  // namespace

std::vector<BenchCase> default_bench_cases() {
  std::vector<BenchCase> cases;
  for (const char* sc : {"s_shape_free", "s_shape_two_groups", "corner_180_two_groups"}) {
    for (const char* m : {"point_mass", "kinematic", "linear_kinematic", "dynamic"}) {
      cases.push_back({"table2", sc, m, "ipopt", 60, -1, 0.0});
    }
  }
  for (int n : {30, 60, 120})
    cases.push_back({"scaling_N", "s_shape_two_groups", "kinematic", "ipopt", n, -1, 0.0});
  for (int o : {1, 4, 16})
    cases.push_back({"scaling_objects", "s_shape_free", "kinematic", "ipopt", 60, o, 0.0});
  return cases;
}

BenchRow run_bench_case(const BenchCase& c) {
  std::vector<std::string> overrides = {"loop.planner_model=\"" + c.model + "\"",
                                        "loop.solver=\"" + c.solver + "\"",
                                        "horizon.num_steps=" + std::to_string(c.num_steps),
                                        // Measure slow solves instead of cutting them off.
                                        "solver.time_budget_s=5.0"};
  if (c.duration_s > 0.0) overrides.push_back("loop.duration_s=" + std::to_string(c.duration_s));
  Scenario sc = commonroad::load_any_scenario(c.scenario, overrides);
  if (c.objects >= 0) {
    sc.agents.clear();
    add_parked_cars(&sc, c.objects);
  }
  const RunResult run = run_closed_loop(sc);
  BenchRow row;
  row.bench = c;
  row.objects = static_cast<int>(sc.agents.size());
  row.collisions = run.summary.collisions;
  std::vector<double> ms, iters;
  double solve_s = 0.0, deriv_s = 0.0, func_s = 0.0, lin_s = 0.0;
  double facts = 0.0, solves = 0.0, total_iters = 0.0;
  const double t_pin = sc.config.ocp.pinned_steps * sc.config.ocp.sample_time_s;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const PlannerStep& p = run.steps[i];
    if (!p.solved) ++row.failures;
    const double total_ms = p.summary.wall_time_s * 1e3 + p.setup_ms;
    if (i == 0) {
      row.cold_ms = total_ms;
      continue;
    }
    ms.push_back(total_ms);
    iters.push_back(p.summary.iterations);
    if (total_ms > t_pin * 1e3) ++row.over_t_pin;
    solve_s += p.summary.wall_time_s + p.setup_ms * 1e-3;
    deriv_s += p.summary.derivative_time_s;
    func_s += p.summary.function_time_s;
    lin_s += std::max(0.0, p.summary.linear_solver_time_s);
    facts += std::max(0, p.summary.kkt_factorizations);
    solves += std::max(0, p.summary.kkt_solves);
    total_iters += p.summary.iterations;
    row.variables = p.summary.num_variables;
    row.constraints = p.summary.num_constraints;
  }
  row.replans = static_cast<int>(ms.size());
  row.median_ms = percentile(ms, 0.5);
  row.p95_ms = percentile(ms, 0.95);
  row.max_ms = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  row.avg_ms = ms.empty() ? 0.0 : std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
  row.iterations_median = percentile(iters, 0.5);
  if (solve_s > 0.0) {
    row.derivative_share = deriv_s / solve_s;
    row.function_share = func_s / solve_s;
    row.linear_solver_share = lin_s / solve_s;
  }
  if (total_iters > 0.0) {
    row.kkt_factorizations_per_iteration = facts / total_iters;
    row.kkt_solves_per_iteration = solves / total_iters;
  }
  return row;
}

nlohmann::json bench_row_to_json(const BenchRow& r) {
  return {{"label", r.bench.label},
          {"scenario", r.bench.scenario},
          {"model", r.bench.model},
          {"solver", r.bench.solver},
          {"N", r.bench.num_steps},
          {"objects", r.objects},
          {"replans", r.replans},
          {"variables", r.variables},
          {"constraints", r.constraints},
          {"median_ms", r.median_ms},
          {"avg_ms", r.avg_ms},
          {"p95_ms", r.p95_ms},
          {"max_ms", r.max_ms},
          {"cold_ms", r.cold_ms},
          {"iterations_median", r.iterations_median},
          {"derivative_share", r.derivative_share},
          {"function_share", r.function_share},
          {"linear_solver_share", r.linear_solver_share},
          {"kkt_factorizations_per_iteration", r.kkt_factorizations_per_iteration},
          {"kkt_solves_per_iteration", r.kkt_solves_per_iteration},
          {"over_t_pin", r.over_t_pin},
          {"failures", r.failures},
          {"collisions", r.collisions}};
}

std::string bench_table_markdown(const std::vector<BenchRow>& rows) {
  plot::Table t({"case", "scenario", "model", "N", "objects", "n", "replans", "median ms", "avg ms",
                 "max ms", "iters", "deriv %", "MUMPS %", "fact/it", "> t_pin", "fail"});
  auto f = [](double v, int prec) {
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(prec);
    o << v;
    return o.str();
  };
  for (const BenchRow& r : rows) {
    t.add_row({r.bench.label, r.bench.scenario, r.bench.model, std::to_string(r.bench.num_steps),
               std::to_string(r.objects), std::to_string(r.variables), std::to_string(r.replans),
               f(r.median_ms, 1), f(r.avg_ms, 1), f(r.max_ms, 1), f(r.iterations_median, 0),
               f(100.0 * r.derivative_share, 1), f(100.0 * r.linear_solver_share, 1),
               f(r.kkt_factorizations_per_iteration, 2), std::to_string(r.over_t_pin),
               std::to_string(r.failures)});
  }
  return t.to_markdown();
}

}  // namespace dtmpc
