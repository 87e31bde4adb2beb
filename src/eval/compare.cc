// The backend comparison: the single-instance and closed-loop solves (dtmpc/eval/compare.h).

#include "dtmpc/eval/compare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "dtmpc/core/percentile.h"
#include "dtmpc/environment/perception.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// log(b / a) / log(N_b / N_a), or inf when it is undefined.
double exponent(double a, double b, int na, int nb) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b) || na == nb) return kInf;
  return std::log(b / a) / std::log(static_cast<double>(nb) / na);
}

GrowthPoint growth_point(const InstanceResult& r) {
  const SolveSummary& s = r.step.summary;
  GrowthPoint q;
  q.num_steps = r.num_steps;
  q.num_variables = r.num_variables;
  q.time_ms = s.wall_time_s * 1e3;
  if (s.iterations > 0) q.ms_per_iteration = q.time_ms / s.iterations;
  q.usable = s.usable();
  q.status = std::string(to_string(s.status));
  return q;
}

}  // namespace

InstanceResult solve_first_replan(const Scenario& scenario, const std::string& backend) {
  const RunConfig& cfg = scenario.config;
  World world(scenario);
  Sensor sensor(scenario, cfg.sensor);
  Planner planner(scenario, make_solver(backend, backend_options(cfg)));
  EgoTruth ego;
  ego.state = initial_ego_state(scenario, cfg.loop.sim_model.value_or(cfg.loop.planner_model));
  const double ego_s = scenario.ego.s_m;
  const Perception perception = sensor.sense(world, ego, ego_s);
  const std::vector<double> x0 = planner.mpcc_state(perception.ego_state, ego_s);
  const std::vector<double> hold = planner.hold_input(planner.mpcc_state(ego.state, ego_s));
  std::vector<double> pinned;
  for (int i = 0; i < cfg.ocp.pinned_steps; ++i)
    pinned.insert(pinned.end(), hold.begin(), hold.end());
  InstanceResult r;
  r.backend = backend;
  r.num_steps = cfg.ocp.num_steps;
  r.step = planner.replan(0.0, x0, pinned, perception);
  r.num_variables = r.step.summary.num_variables;
  r.num_constraints = r.step.summary.num_constraints;
  return r;
}

std::vector<GrowthRow> growth_rows(const std::vector<InstanceResult>& instances,
                                   const std::vector<std::string>& backends,
                                   const std::vector<int>& horizons) {
  std::vector<GrowthRow> rows;
  if (horizons.size() < 2) return rows;
  for (const std::string& b : backends) {
    GrowthRow row;
    row.backend = b;
    for (int N : horizons) {
      for (const InstanceResult& r : instances) {
        if (r.backend == b && r.num_steps == N) row.points.push_back(growth_point(r));
      }
    }
    if (row.points.size() >= 2) {
      const GrowthPoint& a = row.points.front();
      const GrowthPoint& z = row.points.back();
      if (a.usable && z.usable)
        row.exponent_time = exponent(a.time_ms, z.time_ms, a.num_steps, z.num_steps);
      row.exponent_per_iteration =
          exponent(a.ms_per_iteration, z.ms_per_iteration, a.num_steps, z.num_steps);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

LoopResult run_compare_loop(const Scenario& scenario, const std::string& backend,
                            double tolerance) {
  Scenario s = scenario;
  s.config.loop.solver = backend;
  std::fprintf(stderr, "closed loop %s:", backend.c_str());
  std::fflush(stderr);
  double next = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult run = run_closed_loop(s, [&](double t, double) {
    if (t + 1e-9 < next) return;
    std::fprintf(stderr, " %.0f", t);
    std::fflush(stderr);
    next = std::floor(t) + 1.0;
  });
  LoopResult r;
  r.backend = backend;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.summary = run.summary;
  std::vector<double> costs;
  for (const PlannerStep& step : run.steps) {
    if (!step.solved) continue;
    ++r.accepted;
    costs.push_back(step.evaluation.total_cost);
    const double v = step.evaluation.max_violation_overall();
    r.max_violation = std::max(r.max_violation, v);
    if (!(v <= tolerance)) ++r.accepted_over_tolerance;
  }
  r.cost_median = costs.empty() ? kInf : median(costs);  // n/a: no plan was accepted
  if (r.accepted == 0) r.max_violation = kInf;
  r.safe = run.summary.collisions == 0 && r.accepted_over_tolerance == 0;
  std::fprintf(stderr, " s: %d replans, %d failed, %d deadline misses, %s (%.1f s wall)\n",
               run.summary.replans, run.summary.solver_failures, run.summary.deadline_misses,
               r.safe ? "safe" : "UNSAFE", r.wall_s);
  return r;
}

CompareResults run_comparison(const CompareRequest& request) {
  const Scenario& scenario = request.scenario;
  const std::vector<std::string>& backends = request.backends;
  std::fprintf(stderr, "dtmpc compare %s: %zu single instances, %zu closed loops\n",
               scenario.name.c_str(), request.horizons.size() * backends.size(),
               request.closed_loop ? backends.size() : size_t{0});
  CompareResults results;
  for (int N : request.horizons) {
    Scenario s = scenario;
    s.config.ocp.num_steps = N;
    s.config.solver.time_budget_s = request.instance_budget_s;
    for (const std::string& b : backends) {
      std::fprintf(stderr, "instance N=%d %s ...", N, b.c_str());
      std::fflush(stderr);
      results.instances.push_back(solve_first_replan(s, b));
      const SolveSummary& sum = results.instances.back().step.summary;
      std::fprintf(stderr, " %s, %.1f ms\n", std::string(to_string(sum.status)).c_str(),
                   sum.wall_time_s * 1e3);
    }
  }
  results.growth = growth_rows(results.instances, backends, request.horizons);
  if (request.closed_loop) {
    for (const std::string& b : backends) {
      results.loops.push_back(run_compare_loop(scenario, b, request.tolerance));
    }
  }
  return results;
}

}  // namespace dtmpc
