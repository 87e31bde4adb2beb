#include "dtmpc/sim/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "dtmpc/core/percentile.h"
#include "dtmpc/planner/replan_deadline.h"
#include "dtmpc/sim/goal.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"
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

}  // namespace

RunSummary summarize(const RunResult& run) {
  RunSummary s;
  const double inf = std::numeric_limits<double>::infinity();
  s.min_clearance_m = inf;
  s.min_true_gap_m = inf;
  s.min_chance_margin_m = inf;
  s.min_z_plan_margin_m = inf;
  s.min_speed_mps = inf;
  // t_s of each tick: that of the replan which commanded it (an edit may change t_s)
  std::vector<double> tick_dt(run.ticks.size(), run.config.ocp.sample_time_s);
  if (!run.edits.empty()) {
    for (size_t r = 0; r < run.contexts.size(); ++r) {
      const ReplanContext& c = run.contexts[r];
      const double dt_r = run.config_at(static_cast<int>(r)).ocp.sample_time_s;
      for (int i = c.first_tick; i < c.first_tick + c.num_ticks; ++i) tick_dt.at(i) = dt_r;
    }
  }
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
      const double j = (t.accel_mps2 - run.ticks[i - 1].accel_mps2) / tick_dt[i];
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
    if (p.summary.ran()) {
      ms.push_back(p.summary.wall_time_s * 1e3);
      iters.push_back(p.summary.iterations);
    }
    if (p.summary.status == SolveStatus::kInfeasible) ++s.infeasible_replans;
    if (p.summary.status == SolveStatus::kTimeLimit) ++s.time_limit_replans;
    if (p.deadline_missed) {
      ++s.deadline_misses;
      if (p.summary.usable()) ++s.late_replans;
    } else if (!p.solved) {
      ++s.solver_failures;
    }
    if (p.continued) ++s.continued_replans;
    if (p.committed()) {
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

std::vector<EgoSample> ego_samples(const RunResult& run) {
  std::vector<EgoSample> out;
  if (!run.initial_ego.empty()) out.push_back(ego_sample(0.0, run.initial_ego));
  for (const Tick& t : run.ticks) out.push_back(ego_sample(t.time_s, t.ego));
  return out;
}

void judge_goal_of(const Scenario& scenario, RunResult* run) {
  if (!scenario.goal) return;
  const GoalVerdict g = judge_goal(*scenario.goal, ego_samples(*run));
  run->summary.goal_reached = g.reached;
  run->summary.goal_note = g.note;
}

namespace {

/// "object X reported inside the ego" when a perceived object's footprint
/// overlaps the ego's measured one, else "".
std::string object_inside_ego(const Perception& p, const VehicleParams& vehicle) {
  const OrientedBox ego{
      {p.ego_state[0], p.ego_state[1]}, p.ego_state[2], vehicle.length_m, vehicle.width_m};
  for (const PerceivedObject& ob : p.objects) {
    if (boxes_overlap(ego, {{ob.x_m, ob.y_m}, ob.heading_rad, ob.length_m, ob.width_m})) {
      return "object " + ob.id + " reported inside the ego: no plan, Z-plan";
    }
  }
  return "";
}

}  // namespace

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

const RunConfig& RunResult::config_at(int index) const {
  const RunConfig* c = &config;
  for (const AppliedEdit& e : edits) {
    if (e.before_replan <= index) c = &e.scenario->config;
  }
  return *c;
}

namespace {

/// The true ego state `x` of simulated model `from` in the layout of `to` (LoopSimulation::rebind).
std::vector<double> convert_ego_state(std::vector<double> x, VehicleModelKind to,
                                      const Route& route, double s_m) {
  const bool dynamic = to == VehicleModelKind::kDynamic;
  if (dynamic && x.size() < 6) {
    x.resize(4);
    x.push_back(0.0);
    x.push_back(x[3] * route.curvature(s_m));
  } else if (!dynamic && x.size() > 4) {
    x.resize(4);
  }
  return x;
}

}  // namespace

struct LoopSimulation::State {
  State(const Scenario& scenario, const Planner& planner)
      : world(scenario), sensor(scenario, scenario.config.sensor), queue(planner) {}
  /// The state of an edited scenario continuing `previous` (rebind).
  State(const Scenario& scenario, const State& previous, std::vector<std::string>* moved)
      : world(scenario, previous.world, moved),
        sensor(scenario, scenario.config.sensor, previous.sensor),
        queue(previous.queue),
        ego(previous.ego),
        ego_s(previous.ego_s),
        last_measured(previous.last_measured),
        executed_since(previous.executed_since) {}
  World world;
  Sensor sensor;
  CommandQueue queue;
  EgoTruth ego;
  double ego_s = 0.0;
  /// The truth at the replan begun last (finished into RunResult::contexts).
  ReplanContext context;
  /// The last usable measurement and the inputs executed since (dead reckoning
  /// when a frame is dropped or rejected).
  std::vector<double> last_measured;
  std::vector<std::vector<double>> executed_since;
};

LoopSimulation::LoopSimulation(const Scenario& scenario, const Planner& helpers, LoopHooks hooks)
    : scenario_(&scenario),
      planner_(&helpers),
      hooks_(std::move(hooks)),
      state_(std::make_unique<State>(scenario, helpers)) {
  run_.scenario = scenario.name;
  run_.config = scenario.config;
  const RunConfig& cfg = scenario.config;
  const VehicleModelKind sim_model = cfg.loop.sim_model.value_or(cfg.loop.planner_model);
  // Initial true ego state on its route.
  EgoTruth& ego = state_->ego;
  ego.state = initial_ego_state(scenario, sim_model);
  run_.initial_ego = ego.state;
  // The goal region ends the run at the first state that reaches it.
  goal_reached_ = reaches_goal(0.0, ego.state);
  state_->ego_s = scenario.ego.s_m;
  state_->last_measured = planner_->mpcc_state(ego.state, state_->ego_s);
  // Inputs committed for the coming ticks start with a steady hold, as if a previous plan had
  // pinned them.
  state_->queue.hold(planner_->mpcc_state(ego.state, state_->ego_s));
  total_ticks_ = static_cast<int>(std::llround(cfg.loop.duration_s / cfg.ocp.sample_time_s));
}

LoopSimulation::~LoopSimulation() = default;

bool LoopSimulation::reaches_goal(double t_s, const std::vector<double>& ego) const {
  return scenario_->goal && goal_met(*scenario_->goal, ego_sample(t_s, ego));
}

double LoopSimulation::time_s() const {
  return time_base_s_ + (tick_ - tick_base_) * scenario_->config.ocp.sample_time_s;
}

std::vector<std::string> LoopSimulation::rebind(const Scenario& scenario, const Planner& helpers,
                                                bool keep_pinned_inputs) {
  const RunConfig& before = scenario_->config;
  const RunConfig& after = scenario.config;
  const double t = time_s();
  std::vector<std::string> moved;
  auto next = std::make_unique<State>(scenario, *state_, &moved);
  const VehicleModelKind sim_model = after.loop.sim_model.value_or(after.loop.planner_model);
  const Route& route = *scenario.route(scenario.ego.route).route;
  next->ego.state = convert_ego_state(next->ego.state, sim_model, route, next->ego_s);
  if (mpcc_state_dim(before.loop.planner_model) != mpcc_state_dim(after.loop.planner_model)) {
    // the last measurement in the new planner's MPCC layout ([x, y, psi, v, (v_y, r)], s)
    const std::vector<double>& m = next->last_measured;
    next->last_measured = helpers.mpcc_state(std::vector<double>(m.begin(), m.end() - 1), m.back());
  }
  if (keep_pinned_inputs) {
    next->queue.rebind(helpers);
  } else {
    next->queue = CommandQueue(helpers);
    next->queue.hold(helpers.mpcc_state(next->ego.state, next->ego_s));
  }
  state_ = std::move(next);
  scenario_ = &scenario;
  planner_ = &helpers;
  // Time goes on from t with the new t_s; the run ends at the new duration.
  time_base_s_ = t;
  tick_base_ = tick_;
  const double dt = after.ocp.sample_time_s;
  total_ticks_ =
      tick_ + static_cast<int>(std::max(0LL, std::llround((after.loop.duration_s - t) / dt)));
  return moved;
}

void LoopSimulation::record_edit(AppliedEdit edit, const nlohmann::json& initial_document) {
  if (run_.edits.empty()) run_.document = initial_document;
  run_.edits.push_back(std::move(edit));
}

const LoopSimulation::Request& LoopSimulation::begin_replan() {
  State& st = *state_;
  request_.time_s = time_s();
  // Perception and the measured MPCC state (without a usable measurement: the last one rolled
  // forward over the inputs executed since).
  request_.perception = st.sensor.sense(st.world, st.ego, st.ego_s);
  request_.fault.clear();
  Perception& perception = request_.perception;
  if (hooks_.perception_filter && !hooks_.perception_filter(&perception)) {
    request_.fault = "perception frame dropped";
  } else if (std::string why; !perception.IsValid(&why)) {
    request_.fault = "perception rejected: " + why;
  } else if (perception.ego_state.size() != st.ego.state.size()) {
    request_.fault = "perception rejected: ego_state has " +
                     std::to_string(perception.ego_state.size()) + " values, expected " +
                     std::to_string(st.ego.state.size());
  }
  if (request_.fault.empty()) {
    st.last_measured = planner_->mpcc_state(perception.ego_state, st.ego_s);
    st.executed_since.clear();
    // An object reported overlapping the ego's measured footprint: a contact has happened or the
    // perception is wrong; either way no plan is made and the vehicle brakes (the soft g_crc rows
    // would let a solver accept a plan through the object).
    request_.fault = object_inside_ego(perception, scenario_->config.ocp.vehicle);
  }
  request_.x0 = planner_->predict_state(st.last_measured, st.executed_since);
  // Pinned inputs: the next k committed ones; missing ones are the Z-plan.
  request_.pinned = st.queue.pinned(request_.x0);
  // What surrounded this replan, for the run log and the dashboard (never the planner's input).
  st.context = ReplanContext{};
  st.context.ego = st.ego.state;
  st.context.ego_s_m = st.ego_s;
  for (int a = 0; a < st.world.num_agents(); ++a) {
    const Eigen::Vector2d pa = st.world.agent_position(a);
    st.context.agents.push_back({st.world.spec(a).id, pa.x(), pa.y(), st.world.agent_heading(a),
                                 st.world.agent(a).speed_mps, st.world.agent(a).s_m,
                                 st.world.spec(a).real});
  }
  return request_;
}

void LoopSimulation::finish_replan(PlannerStep step, std::optional<ReplanRecord> record) {
  State& st = *state_;
  const RunConfig& cfg = scenario_->config;
  const OcpOptions& o = cfg.ocp;
  const int k = o.pinned_steps;
  const double dt = o.sample_time_s;
  // Tick times from the time base (an edit that changed t_s started a new one).
  auto tick_time = [&](int tick) { return time_base_s_ + (tick - tick_base_) * dt; };
  const VehicleModelKind sim_model = cfg.loop.sim_model.value_or(cfg.loop.planner_model);
  const Route& route = *scenario_->route(scenario_->ego.route).route;
  // Commit: after the pinned k inputs, the C segment of an accepted plan; else nothing new.
  st.queue.commit(step);
  run_.records.push_back(record
                             ? std::move(*record)
                             : make_replan_record(step, static_cast<int>(run_.steps.size()), cfg));
  run_.steps.push_back(std::move(step));
  st.context.perception = request_.perception;
  st.context.first_tick = static_cast<int>(run_.ticks.size());

  // Execute k ticks.
  for (int i = 0; i < k && tick_ < total_ticks_; ++i, ++tick_) {
    CommandQueue::Command c = st.queue.pop();
    std::vector<double>& u = c.input;
    u[1] = step_ego(sim_model, cfg, &st.ego.state, u[0], u[1]);
    st.executed_since.push_back(u);
    st.ego_s = route.cartesian_to_frenet(st.ego.state[0], st.ego.state[1], st.ego_s, 10.0).s;
    st.world.step(dt, st.ego_s);
    Tick tk;
    tk.time_s = tick_time(tick_ + 1);
    tk.ego = st.ego.state;
    tk.s_m = st.ego_s;
    tk.delta_rad = u[0];
    tk.accel_mps2 = u[1];
    tk.fallback = c.z_plan;
    tk.z_plan = c.z_plan;
    const OrientedBox ego_box{st.ego.position(), st.ego.state[2], o.vehicle.length_m,
                              o.vehicle.width_m};
    tk.min_gap_m = std::numeric_limits<double>::infinity();
    for (int a = 0; a < st.world.num_agents(); ++a) {
      if (!st.world.spec(a).real || !st.world.agent(a).present) continue;
      const OrientedBox box = st.world.agent_box(a);
      if (boxes_overlap(ego_box, box)) tk.collision = true;
      tk.min_gap_m = std::min(tk.min_gap_m, box_distance(ego_box, box));
    }
    run_.ticks.push_back(tk);
    if (reaches_goal(tk.time_s, tk.ego)) {
      goal_reached_ = true;
      ++tick_;
      break;
    }
  }
  st.context.num_ticks = static_cast<int>(run_.ticks.size()) - st.context.first_tick;
  run_.contexts.push_back(std::move(st.context));
}

RunResult LoopSimulation::result() {
  run_.summary = summarize(run_);
  judge_goal_of(*scenario_, &run_);
  return run_;
}

}  // namespace dtmpc
