#include "dtmpc/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/planner/braking_reference.h"
#include "dtmpc/planner/command_queue.h"
#include "dtmpc/planner/plan_verdict.h"
#include "dtmpc/planner/replan_deadline.h"
#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/uncertainty/quantile.h"

namespace dtmpc {
namespace {
/// Largest constraint violation of the primal warm start (natural units of
/// each family) for which the previous replan's multipliers are reused.
constexpr double kDualWarmStartMaxViolation = 0.5;
/// A dual-warm-started solve that needs more iterations than this (ordinary
/// warm replans need 3-6, a cold start ~10) hands no multipliers on: the next
/// replan starts Ipopt's duals cold. Measured (iteration sums over the closed
/// loops of both two-group scenarios, kinematic and dynamic): 12 beat 8 and
/// 10 and never handing them on.
constexpr int kDualWarmStartMaxIterations = 12;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

Planner::Planner(const Scenario& scenario, std::unique_ptr<Solver> solver,
                 std::unique_ptr<DecisionFunction> decision)
    : scenario_(scenario),
      config_(scenario.config),
      solver_(std::move(solver)),
      decision_(decision ? std::move(decision) : default_decision_function(scenario)) {
  const RouteSpec& ego = scenario.route(scenario.ego.route);
  route_ = ego.route;
  speed_limit_mps_ = ego.speed_limit_mps;
  if (scenario.goal) goal_approaches_ = goal_approaches(*scenario.goal, *route_);
  if (config_.loop.planner_model == VehicleModelKind::kDynamic) {
    config_.ocp.substeps = std::max(config_.ocp.substeps, config_.loop.dynamic_substeps);
  }
  nx_ = mpcc_state_dim(config_.loop.planner_model);
}

std::vector<double> Planner::mpcc_state(const std::vector<double>& ego, double s_hint) const {
  std::vector<double> x(nx_, 0.0);
  for (int i = 0; i < 4; ++i) x[i] = ego[i];
  x[StateIndex::kV] = std::max(0.0, x[StateIndex::kV]);  // a noisy measurement may dip below 0
  const double s = route_->cartesian_to_frenet(ego[0], ego[1], s_hint, 10.0).s;
  if (nx_ == 7) {
    if (ego.size() >= 6) {
      x[4] = ego[4];
      x[5] = ego[5];
    } else {
      x[5] = ego[3] * route_->curvature(s);  // steady cornering yaw rate
    }
  }
  x[StateIndex::s(nx_)] = s;
  return x;
}

std::vector<double> Planner::hold_input(const std::vector<double>& x) const {
  const double s = x[StateIndex::s(nx_)];
  const double L = config_.ocp.vehicle.wheelbase_m();
  const double max_steer = config_.ocp.vehicle.max_steer_rad;
  return {std::clamp(std::atan(L * route_->curvature(s)), -max_steer, max_steer), 0.0,
          std::max(0.0, x[StateIndex::kV])};
}

std::vector<double> Planner::route_following_input(const std::vector<double>& x,
                                                   double accel) const {
  const OcpOptions& o = config_.ocp;
  std::vector<double> u = hold_input(x);
  // Steer back towards the route: feed-forward curvature plus a small
  // proportional correction of the lateral offset and the heading error.
  const RoutePoint<double> r = route_->reference_point(x[StateIndex::s(nx_)]);
  const double d = -(r.x - x[0]) * r.sin_heading + (r.y - x[1]) * r.cos_heading;  // e_lon
  const double heading_error =
      std::remainder(x[StateIndex::kPsi] - std::atan2(r.sin_heading, r.cos_heading), 2 * M_PI);
  u[InputIndex::kDelta] = std::clamp(u[InputIndex::kDelta] + 0.05 * d - 0.5 * heading_error,
                                     -o.vehicle.max_steer_rad, o.vehicle.max_steer_rad);
  const double v = std::max(0.0, x[StateIndex::kV]);
  u[InputIndex::kAccel] = std::max(accel, -v / o.sample_time_s);
  return u;
}

std::vector<double> Planner::predict_state(std::vector<double> x,
                                           const std::vector<std::vector<double>>& inputs) const {
  std::vector<double> next(nx_);
  for (const std::vector<double>& u : inputs) {
    step_vehicle(config_.loop.planner_model, config_.ocp, x.data(), u.data(), next.data());
    next[StateIndex::kV] = std::max(0.0, next[StateIndex::kV]);
    x = next;
  }
  return x;
}

double Planner::committed_clearance(const Plan& plan, const OcpScene& scene) const {
  const OcpOptions& o = config_.ocp;
  const EgoCircles circles = EgoCircles::covering(o.vehicle.length_m, o.vehicle.width_m);
  const double q = chance_quantile(o.risk_alpha);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= plan.layout.safety_end(); ++i) {
    const double* x = plan.state(0, i);
    for (int idx : scene.safety_objects) {
      const ObjectPrediction& ob = scene.objects[idx];
      const EllipseObstacle e = occupancy_ellipse(ob, ob.samples[i], q);
      for (int c = 0; c < 3; ++c) {
        double cx, cy;
        ego_circle_center(x[0], x[1], x[2], circles, c, &cx, &cy);
        best = std::min(best, circle_ellipse_clearance(cx, cy, circles.radius_m, e));
      }
    }
  }
  return best;
}

PlannerMemory Planner::release_memory() {
  PlannerMemory m;
  m.last_plan = std::move(last_plan_);
  m.warm_plan = std::move(warm_plan_);
  m.warm_duals = std::move(warm_duals_);
  m.warm_age = warm_age_;
  m.replanned = replanned_;
  m.intersection_known = std::move(intersection_known_);
  m.tracker = std::move(tracker_);
  last_plan_.reset();
  warm_plan_.reset();
  warm_duals_.reset();
  warm_age_ = 0;
  replanned_ = false;
  intersection_known_.clear();
  tracker_ = ObjectTracker{};
  return m;
}

void Planner::adopt_memory(PlannerMemory memory, bool keep_warm_start, bool keep_multipliers,
                           const std::vector<std::string>& forget_objects) {
  last_plan_ = std::move(memory.last_plan);
  intersection_known_ = std::move(memory.intersection_known);
  tracker_ = std::move(memory.tracker);
  for (const std::string& id : forget_objects) tracker_.forget(id);
  if (keep_warm_start) {
    warm_plan_ = std::move(memory.warm_plan);
    warm_age_ = memory.warm_age;
    if (keep_multipliers) warm_duals_ = std::move(memory.warm_duals);
    replanned_ = memory.replanned;
  } else {
    // A cold start, as a run's first solve: the first solve's budget.
    replanned_ = false;
  }
}

PlannerStep Planner::replan(double time_s, const std::vector<double>& x0,
                            const std::vector<double>& pinned, const Perception& perception) {
  const auto t0 = Clock::now();
  PlannerStep step = replan_unclocked(time_s, x0, pinned, perception);
  step.replan_ms = ms_since(t0);
  return step;
}

PlannerStep Planner::replan_unclocked(double time_s, const std::vector<double>& x0,
                                      const std::vector<double>& pinned,
                                      const Perception& perception) {
  const auto t0 = Clock::now();
  PlannerStep step;
  step.time_s = time_s;
  step.x0 = x0;
  step.pinned = pinned;
  const OcpOptions& o = config_.ocp;
  if (static_cast<int>(x0.size()) != nx_ ||
      static_cast<int>(pinned.size()) != o.pinned_steps * kMpccInputDim || !all_finite(x0) ||
      !all_finite(pinned)) {
    PlannerStep invalid = no_plan_step(
        config_, time_s, "measured state or pinned inputs are not finite or have the wrong size");
    invalid.x0 = x0;
    invalid.pinned = pinned;
    invalid.summary.status = SolveStatus::kInvalidProblem;
    invalid.summary.solver = solver_->name();
    return invalid;
  }
  clip_pinned_at_standstill(x0[StateIndex::kV], o.sample_time_s, &step.pinned);
  const std::vector<double>& pinned_ok = step.pinned;
  step.scene = build_scene(x0, perception, &step.decision);
  // At and near standstill g_cnt contains the braking rollout: feasible by
  // construction. A moving vehicle keeps the configured bounds.
  if (x0[StateIndex::kV] < kNearStandstillMps) {
    step.scene.reference_contouring = braking_reference_contouring(*this, x0, pinned_ok);
  }
  Plan guess = initial_guess(x0, pinned_ok, step.scene);
  // The pinned inputs are the committed segment of the previous replan when that replan, k
  // steps ago, committed a plan; otherwise the loop has run out into the Z-plan.
  OcpInitialState initial{x0, pinned_ok};
  initial.pinned_from_plan =
      !last_plan_ || std::lround((time_s - last_plan_time_s_) / o.sample_time_s) == o.pinned_steps;
  OcpProblem problem;
  try {
    problem = build_ocp_problem(config_.loop.planner_model, o, step.scene, initial, guess);
  } catch (const std::exception& e) {
    step.summary.status = SolveStatus::kInvalidProblem;
    step.summary.solver = solver_->name();
    step.summary.message = std::string("OCP construction failed: ") + e.what();
    step.note = step.summary.message;
    return step;
  }
  const std::unique_ptr<OcpTranscription> nlp = solver_->transcribe(problem);
  // The previous multipliers only help near the previous optimum: when the
  // shifted warm start violates a constraint noticeably (an open-loop rollout
  // of the dynamic bicycle can drift far off in a corner), Ipopt starts cold.
  bool warm_duals = false;
  if (warm_duals_ && warm_plan_ &&
      evaluate_plan(problem, guess).max_violation_overall() <= kDualWarmStartMaxViolation) {
    warm_duals = nlp->start_duals_from(*warm_duals_, o.pinned_steps * warm_age_);
  }
  step.setup_ms = ms_since(t0);
  std::vector<double> x;
  // The solving backend's own iteration rate (iterations budget mode).
  SolverOptions solve_options = dtmpc::solve_options(config_);
  solve_options.time_budget_s = next_time_budget_s();
  step.time_budget_s = solve_options.time_budget_s;
  step.iteration_budget = solve_options.iteration_budget();
  replanned_ = true;
  step.summary = solver_->solve(*nlp, solve_options, &x);
  step.plan = nlp->solution_plan();
  step.evaluation = evaluate_plan(problem, step.plan);
  step.deadline_missed = step.summary.status == SolveStatus::kTimeLimit;
  // The verdict: a usable solution whose committed segment is safe to execute, judged by what
  // it can still change (planner/plan_verdict.h).
  const Plan reference = braking_reference_plan(*this, x0, pinned_ok, step.scene);
  if (!step.summary.usable()) {
    step.note = "solver: " + std::string(to_string(step.summary.status));
  } else if (step.plan.num_branches() != problem.layout.num_branches) {
    step.note = "rejected: the solver returned no plan of this layout";
  } else if (const PlanVerdict verdict = judge_plan(problem, step.scene, step.plan, reference);
             !verdict.accepted) {
    step.note = "verdict: " + verdict.reason;
  } else {
    step.solved = true;
  }
  // In the wall-clock mode a plan that came too late is not executed (the loops check again).
  enforce_replan_deadline(config_, &step);
  // The next warm start: this solution (also one the verdict rejected: it is this problem's
  // optimum), or the last iterate of a solve that stopped early (time or iteration limit), if it
  // is finite and nearly dynamically consistent; otherwise the older warm start, one replan older.
  const bool stopped_early = step.summary.status == SolveStatus::kTimeLimit ||
                             step.summary.status == SolveStatus::kMaxIterations;
  if ((step.summary.usable() || stopped_early) &&
      (step.plan.num_branches() == problem.layout.num_branches &&
       std::isfinite(step.evaluation.max_violation_overall()) &&
       step.evaluation.max_violation[static_cast<int>(ConstraintFamily::kDynamics)] <=
           kDualWarmStartMaxViolation)) {
    warm_plan_ = step.plan;
    warm_age_ = 1;
    // A dual warm start that took longer than a cold start tracks an optimum
    // that is moving away from the previous one, and the next shift will not
    // do better: corner_180_two_groups from 5.8 s kept the group_a branch in
    // its stop-before-the-obstacle local minimum (v = 0 on its bound for ~20
    // stages) at 13-29 iterations per replan, while Ipopt's own start on the
    // same NLPs mostly lands in the cheaper passing minimum (objective 432
    // vs 482 at 6.8 s). The replan after such a solve starts Ipopt's duals
    // cold; the one after that is warm again.
    if (warm_duals && step.summary.iterations > kDualWarmStartMaxIterations) {
      warm_duals_.reset();
    } else {
      warm_duals_ = nlp->final_duals();
    }
  } else if (warm_plan_) {
    ++warm_age_;
  }
  // Rejected: the previous plan goes on if it is still safe for this replan; the Z-plan is the
  // last resort.
  if (!step.solved) continue_last_plan(problem, reference, &step);
  step.z_plan = make_z_plan(step.plan, nx_, config_.ocp, *route_);
  step.min_clearance_m = committed_clearance(step.plan, step.scene);
  if (step.solved) {
    last_plan_ = step.plan;
    last_plan_time_s_ = time_s;
    last_plan_planned_ = o.num_steps;
  }
  return step;
}

bool Planner::continue_last_plan(const OcpProblem& problem, const Plan& reference,
                                 PlannerStep* step) {
  if (!last_plan_) return false;
  const OcpOptions& o = config_.ocp;
  const int k = o.pinned_steps;
  const int shift =
      static_cast<int>(std::lround((step->time_s - last_plan_time_s_) / o.sample_time_s));
  if (shift < 0 || shift + 2 * k > last_plan_planned_) {
    step->note += "; the previous plan does not reach 2k from here";
    return false;
  }
  const Plan& old = *last_plan_;
  std::vector<int> order(old.num_branches());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return old.weights[a] > old.weights[b]; });
  std::string first_reason;
  for (int branch : order) {
    Plan candidate = continuation(old, shift, branch, step->x0, step->pinned, step->scene);
    const PlanVerdict verdict = judge_plan(problem, step->scene, candidate, reference);
    if (!verdict.accepted) {
      if (first_reason.empty()) first_reason = verdict.reason;
      continue;
    }
    step->note += "; the previous plan continues (" + old.maneuver_names[branch] +
                  ", re-checked against this perception)";
    step->plan = std::move(candidate);
    step->evaluation = evaluate_plan(problem, step->plan);
    step->continued = true;
    last_plan_ = step->plan;
    last_plan_time_s_ = step->time_s;
    last_plan_planned_ -= shift;
    return true;
  }
  step->note += "; the previous plan's continuation is rejected too: " + first_reason;
  return false;
}

}  // namespace dtmpc
