#include "dtmpc/sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

#include "dtmpc/sim/commonroad_judge.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"
#include "dtmpc/solvers/backend_registry.h"
#include "dtmpc/vehicle/integrators.h"
#include "dtmpc/vehicle/models.h"

namespace dtmpc {
namespace {

/// Integrates the simulated ego (no MPCC state) over dt with input (delta, a).
/// Returns the executed acceleration (decelerations past standstill are clipped).
double step_ego(VehicleModelKind model, const RunConfig& cfg, std::vector<double>* x, double delta,
                double accel) {
  const double dt = cfg.ocp.sample_time_s;
  // Braking ends at standstill: the vehicle does not reverse.
  accel = std::max(accel, -(*x)[3] / dt);
  const double u[2] = {delta, accel};
  auto run = [&](auto m, int substeps) {
    m.params = cfg.ocp.vehicle;
    std::vector<double> next(x->size());
    integrate(m, cfg.ocp.integrator, substeps, x->data(), u, dt, next.data());
    *x = next;
  };
  switch (model) {
    case VehicleModelKind::kPointMass:
      run(PointMass{}, cfg.ocp.substeps);
      break;
    case VehicleModelKind::kKinematic:
    case VehicleModelKind::kLinearKinematic:
      run(KinematicBicycle{}, cfg.ocp.substeps);
      break;
    case VehicleModelKind::kDynamic:
      run(DynamicBicycle{}, std::max(cfg.ocp.substeps, cfg.loop.dynamic_substeps));
      break;
  }
  (*x)[3] = std::max(0.0, (*x)[3]);
  return accel;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

RunSummary summarize(const RunResult& run) {
  RunSummary s;
  const double inf = std::numeric_limits<double>::infinity();
  s.min_clearance_m = inf;
  s.min_true_gap_m = inf;
  s.min_chance_margin_m = inf;
  s.min_z_plan_margin_m = inf;
  s.min_speed_mps = inf;
  const double dt = run.config.ocp.sample_time_s;
  bool in_contact = false;
  double jerk2 = 0.0;
  int jerks = 0;
  for (size_t i = 0; i < run.ticks.size(); ++i) {
    const Tick& t = run.ticks[i];
    if (t.collision && !in_contact) ++s.collisions;
    in_contact = t.collision;
    s.min_true_gap_m = std::min(s.min_true_gap_m, t.min_gap_m);
    s.max_decel_mps2 = std::max(s.max_decel_mps2, -t.accel_mps2);
    s.min_speed_mps = std::min(s.min_speed_mps, t.ego[3]);
    if (t.fallback) ++s.fallback_steps;
    if (t.z_plan) ++s.z_plan_steps;
    if (i > 0) {
      const double j = (t.accel_mps2 - run.ticks[i - 1].accel_mps2) / dt;
      s.max_abs_jerk_mps3 = std::max(s.max_abs_jerk_mps3, std::abs(j));
      jerk2 += j * j;
      ++jerks;
      s.distance_travelled_m +=
          std::hypot(t.ego[0] - run.ticks[i - 1].ego[0], t.ego[1] - run.ticks[i - 1].ego[1]);
    }
  }
  if (!run.ticks.empty()) s.final_speed_mps = run.ticks.back().ego[3];
  s.rms_jerk_mps3 = jerks > 0 ? std::sqrt(jerk2 / jerks) : 0.0;
  std::vector<double> ms, iters;
  for (const PlannerStep& p : run.steps) {
    ++s.replans;
    ms.push_back(p.summary.wall_time_s * 1e3);
    iters.push_back(p.summary.iterations);
    if (p.summary.status == SolveStatus::kInfeasible) ++s.infeasible_replans;
    if (p.summary.status == SolveStatus::kTimeLimit) ++s.time_limit_replans;
    if (p.deadline_missed) {
      ++s.deadline_misses;
      if (p.summary.usable()) ++s.late_replans;
    } else if (!p.solved) {
      ++s.solver_failures;
    }
    if (p.solved) {
      s.min_clearance_m = std::min(s.min_clearance_m, p.min_clearance_m);
      s.min_chance_margin_m = std::min(s.min_chance_margin_m, p.evaluation.min_chance_margin_m);
      s.min_z_plan_margin_m = std::min(s.min_z_plan_margin_m, p.evaluation.z_plan_margin_m);
    }
  }
  s.solve_ms_median = percentile(ms, 0.5);
  s.solve_ms_p95 = percentile(ms, 0.95);
  s.solve_ms_max = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  s.iterations_median = percentile(iters, 0.5);
  if (s.min_speed_mps == inf) s.min_speed_mps = 0.0;
  return s;
}

std::vector<double> initial_ego_state(const Scenario& scenario, VehicleModelKind sim_model) {
  const Route& route = *scenario.route(scenario.ego.route).route;
  const EgoSpec& e = scenario.ego;
  const Eigen::Vector2d p0 = route.frenet_to_cartesian(e.s_m, e.d_m);
  std::vector<double> state = {p0.x(), p0.y(), e.heading_rad.value_or(route.heading(e.s_m)),
                               e.speed_mps};
  if (sim_model == VehicleModelKind::kDynamic) {
    state.push_back(0.0);
    state.push_back(e.speed_mps * route.curvature(e.s_m));
  }
  return state;
}

RunResult run_closed_loop(const Scenario& scenario, const ProgressCallback& progress) {
  RunResult run;
  run.scenario = scenario.name;
  run.config = scenario.config;
  const RunConfig& cfg = scenario.config;
  const OcpOptions& o = cfg.ocp;
  const int k = o.pinned_steps;
  const int nu = kMpccInputDim;
  const double dt = o.sample_time_s;
  const VehicleModelKind sim_model = cfg.loop.sim_model.value_or(cfg.loop.planner_model);

  World world(scenario);
  Sensor sensor(scenario, cfg.sensor);
  Planner planner(scenario, make_solver(cfg.loop.solver, backend_options(cfg)));
  const RouteSpec& ego_route = scenario.route(scenario.ego.route);
  const Route& route = *ego_route.route;

  EgoTruth ego;
  ego.state = initial_ego_state(scenario, sim_model);
  run.initial_ego = ego.state;
  // The goal region ends the run at the first state that reaches it.
  auto reaches_goal = [&](double t, const std::vector<double>& x) {
    return scenario.goal && goal_met(*scenario.goal, ego_sample(t, x));
  };
  bool goal_reached = reaches_goal(0.0, ego.state);
  double ego_s = scenario.ego.s_m;

  // Inputs committed for the coming ticks (each {delta, a, s_dot}); starts with
  // a steady hold, as if a previous plan had pinned it.
  std::deque<std::vector<double>> queue;
  std::deque<bool> queue_is_z;
  {
    const std::vector<double> hold = planner.hold_input(planner.mpcc_state(ego.state, ego_s));
    for (int i = 0; i < k; ++i) {
      queue.push_back(hold);
      queue_is_z.push_back(false);
    }
  }
  // Validated inputs of the last accepted plan that follow the queue (its C
  // segment is already in the queue; nothing after 2k is validated).
  std::optional<Plan> accepted;

  const int total_ticks = static_cast<int>(std::llround(cfg.loop.duration_s / dt));
  int tick = 0;
  while (tick < total_ticks && !goal_reached) {
    const double t = tick * dt;
    // Perception and the measured MPCC state.
    const Perception perception = sensor.sense(world, ego, ego_s);
    std::vector<double> x0 = planner.mpcc_state(perception.ego_state, ego_s);
    // Pinned inputs: the next k committed ones; missing ones are the Z-plan
    // (full braking along the route from the state the queue leads to).
    if (static_cast<int>(queue.size()) < k) {
      const std::vector<double> from =
          planner.predict_state(x0, std::vector<std::vector<double>>(queue.begin(), queue.end()));
      const std::vector<double> z = planner.z_plan_inputs(from, k - static_cast<int>(queue.size()));
      for (size_t i = 0; i < z.size(); i += nu) {
        queue.emplace_back(z.begin() + i, z.begin() + i + nu);
        queue_is_z.push_back(true);
      }
    }
    std::vector<double> pinned;
    for (int i = 0; i < k; ++i) pinned.insert(pinned.end(), queue[i].begin(), queue[i].end());
    PlannerStep step = planner.replan(t, x0, pinned, perception);
    // The real-time deadline: a plan that took longer than its budget is not
    // executed. In the iterations budget mode the solver's iteration budget
    // is the deadline and no clock may change the outcome.
    if (step.solved && !cfg.solver.deterministic() &&
        step.summary.wall_time_s + step.setup_ms * 1e-3 > step.time_budget_s) {
      step.solved = false;
      step.deadline_missed = true;
      step.note = "over the time budget";
    }
    // Commit: after the pinned k inputs, the C segment of an accepted plan; else
    // nothing new (the queue runs out into the Z-plan).
    while (static_cast<int>(queue.size()) > k) {
      queue.pop_back();
      queue_is_z.pop_back();
    }
    if (step.solved) {
      for (int i = k; i < 2 * k; ++i) {
        const double* u = step.plan.input(0, i);
        queue.emplace_back(u, u + nu);
        queue_is_z.push_back(false);
      }
      accepted = step.plan;
    }
    run.steps.push_back(std::move(step));

    // Execute k ticks.
    for (int i = 0; i < k && tick < total_ticks; ++i, ++tick) {
      std::vector<double> u = queue.front();
      const bool z = queue_is_z.front();
      queue.pop_front();
      queue_is_z.pop_front();
      u[1] = step_ego(sim_model, cfg, &ego.state, u[0], u[1]);
      ego_s = route.cartesian_to_frenet(ego.state[0], ego.state[1], ego_s, 10.0).s;
      world.step(dt, ego_s);
      Tick tk;
      tk.time_s = (tick + 1) * dt;
      tk.ego = ego.state;
      tk.s_m = ego_s;
      tk.delta_rad = u[0];
      tk.accel_mps2 = u[1];
      tk.fallback = z;
      tk.z_plan = z;
      const OrientedBox ego_box{ego.position(), ego.state[2], o.vehicle.length_m,
                                o.vehicle.width_m};
      tk.min_gap_m = std::numeric_limits<double>::infinity();
      for (int a = 0; a < world.num_agents(); ++a) {
        if (!world.spec(a).real || !world.agent(a).present) continue;
        const OrientedBox box = world.agent_box(a);
        if (boxes_overlap(ego_box, box)) tk.collision = true;
        tk.min_gap_m = std::min(tk.min_gap_m, box_distance(ego_box, box));
      }
      run.ticks.push_back(tk);
      if (reaches_goal(tk.time_s, tk.ego)) {
        goal_reached = true;
        ++tick;
        break;
      }
    }
    if (progress) progress(tick * dt, cfg.loop.duration_s);
  }
  (void)accepted;
  run.summary = summarize(run);
  judge_benchmark(scenario, &run);
  return run;
}

}  // namespace dtmpc
