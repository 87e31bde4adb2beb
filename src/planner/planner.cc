#include "dtmpc/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/planner/braking_reference.h"
#include "dtmpc/planner/prediction.h"
#include "dtmpc/safety/chance_constraints.h"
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
/// Largest position drift [m] of the rolled-out warm start from the previous
/// solution before the shifted states are used instead.
constexpr double kRolloutDriftM = 1.0;
}  // namespace
namespace {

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

std::vector<double> Planner::z_plan_inputs(std::vector<double> x, int count) const {
  std::vector<double> out;
  std::vector<double> next(nx_);
  for (int i = 0; i < count; ++i) {
    const std::vector<double> u = route_following_input(x, -config_.ocp.ego_stop.decel_mps2);
    out.insert(out.end(), u.begin(), u.end());
    step_vehicle(config_.loop.planner_model, config_.ocp, x.data(), u.data(), next.data());
    next[StateIndex::kV] = std::max(0.0, next[StateIndex::kV]);
    x = next;
  }
  return out;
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

PerceivedObject Planner::smooth_position(const PerceivedObject& measured, double time_s) {
  // Exponential smoothing of the position along the constant-speed motion
  // the object is measured to have: x <- x + v dt (predict), x <- x + a (z - x)
  // (correct). For independent measurements of standard deviation sigma the
  // estimate's steady-state deviation is sigma sqrt(a / (2 - a)) = 0.42 sigma
  // at a = 0.3, so a replan no longer sees a static obstacle jump by the full
  // measurement noise next to a path that was planned (and pinned) against
  // the previous estimate. The covariance handed on is the measurement's
  // (conservative).
  constexpr double kGain = 0.3;
  PositionTrack& t = position_tracks_[measured.id];
  PerceivedObject p = measured;
  const double dt = time_s - t.time_s;
  if (!t.valid || dt <= 0.0 || dt > 1.0) {
    t = {true, time_s, measured.x_m, measured.y_m, measured.s_on_route_m};
    return p;
  }
  const double step = measured.speed_mps * dt;
  t.x_m += step * std::cos(measured.heading_rad);
  t.y_m += step * std::sin(measured.heading_rad);
  t.s_m += step;
  t.x_m += kGain * (measured.x_m - t.x_m);
  t.y_m += kGain * (measured.y_m - t.y_m);
  t.s_m += kGain * (measured.s_on_route_m - t.s_m);
  t.time_s = time_s;
  p.x_m = t.x_m;
  p.y_m = t.y_m;
  p.s_on_route_m = t.s_m;
  return p;
}

double Planner::track_acceleration(const std::string& id, double time_s, double speed_mps) {
  // Least-squares slope of the measured speed over the last second: the
  // noise of differenced speed measurements (sigma_v sqrt(2) / t_pin) would
  // swamp the deceleration a crossing decision depends on.
  std::deque<std::pair<double, double>>& h = tracks_[id];
  if (!h.empty() && time_s <= h.back().first) h.clear();
  h.emplace_back(time_s, speed_mps);
  while (h.size() > 1 && time_s - h.front().first > 1.0 + 1e-9) h.pop_front();
  if (h.size() < 3) return 0.0;
  double tm = 0.0, vm = 0.0;
  for (const auto& [t, v] : h) {
    tm += t;
    vm += v;
  }
  tm /= h.size();
  vm /= h.size();
  double num = 0.0, den = 0.0;
  for (const auto& [t, v] : h) {
    num += (t - tm) * (v - vm);
    den += (t - tm) * (t - tm);
  }
  return den > 0.0 ? num / den : 0.0;
}

OcpScene Planner::build_scene(const std::vector<double>& x0, const Perception& perception,
                              DecisionResult* decision) {
  const OcpOptions& o = config_.ocp;
  OcpScene scene;
  scene.route = route_;
  scene.speed_limit_mps = speed_limit_mps_;
  const double ego_s = x0[StateIndex::s(nx_)];
  const double v0 = x0[StateIndex::kV];
  std::vector<PerceivedObject> objects;
  std::vector<double> accel;
  for (const PerceivedObject& measured : perception.objects) {
    if (measured.existence_probability < config_.decision.existence_threshold) continue;
    const PerceivedObject p = smooth_position(measured, perception.time_s);
    objects.push_back(p);
    accel.push_back(track_acceleration(p.id, perception.time_s, p.speed_mps));
    // Decelerations below the tracker's noise level (~0.5 m/s^2) are not
    // predicted: constant speed.
    const double a_pred = accel.back() < -0.5 ? accel.back() : 0.0;
    scene.objects.push_back(
        predict_object(p, scenario_, ego_s, o.num_steps, o.sample_time_s, a_pred));
  }
  DecisionInput in;
  in.scenario = &scenario_;
  in.planner = config_.loop.planner;
  in.objects = &objects;
  in.predictions = &scene.objects;
  in.object_accel_mps2 = &accel;
  in.ego_s_m = ego_s;
  in.ego_speed_mps = v0;
  *decision = decision_->decide(in);
  scene.maneuvers = decision->maneuvers;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i)
    scene.safety_objects.push_back(i);
  scene.visible_until_s = ego_s + perception.ego_visible_m;
  // Yield intersections: stop before the merge point while the crossing route
  // is not visible far enough (Section IV-C3). The rule binds every branch.
  const double front = ego_s + 0.5 * o.vehicle.length_m;
  std::optional<double> rule_stop;
  for (size_t j = 0; j < scenario_.intersections.size(); ++j) {
    const IntersectionSpec& x = scenario_.intersections[j];
    if (x.kind != IntersectionSpec::Kind::kYield || front >= x.ego_merge_s_m) continue;
    // The planner learns of an intersection once its merge point is within
    // sensor range (Section VII-A: "initially unaware of the intersection").
    if (intersection_known_.size() != scenario_.intersections.size()) {
      intersection_known_.assign(scenario_.intersections.size(), false);
    }
    const Eigen::Vector2d mp = route_->frenet_to_cartesian(x.ego_merge_s_m, 0.0);
    const Eigen::Vector2d eye = route_->frenet_to_cartesian(front, 0.0);
    if ((mp - eye).norm() <= config_.sensor.range_m) intersection_known_[j] = true;
    if (!intersection_known_[j]) continue;
    const double v_max =
        x.crossing_speed_mps.value_or(scenario_.route(x.crossing_route).speed_limit_mps);
    const double visible =
        j < perception.crossing_visible_m.size() ? perception.crossing_visible_m[j] : 0.0;
    if (yield_required(visible, v0, v_max, config_.decision.comfort_decel_mps2,
                       config_.decision.time_headway_s)) {
      rule_stop = rule_stop ? std::min(*rule_stop, x.ego_merge_s_m) : x.ego_merge_s_m;
    }
  }
  if (rule_stop) {
    for (ManeuverBranch& b : scene.maneuvers) {
      b.stop_before_s_m = b.stop_before_s_m ? std::min(*b.stop_before_s_m, *rule_stop) : *rule_stop;
    }
  }
  // The prefix keeps the Z-plan before the nearest active stop point
  // (eq:chance_constraints_braking_MP_general), from the rule or from F_DT.
  std::optional<double> stop = decision->stop_before_s_m;
  if (rule_stop) stop = stop ? std::min(*stop, *rule_stop) : *rule_stop;
  if (stop && front < *stop) scene.yield_stop_s = stop;
  return scene;
}

Plan Planner::cold_guess(const std::vector<double>& x0, const std::vector<double>& pinned,
                         const OcpScene& scene) const {
  const OcpOptions& o = config_.ocp;
  const int M = static_cast<int>(scene.maneuvers.size());
  Plan plan;
  plan.layout = HorizonLayout{o.num_steps, o.pinned_steps, M};
  plan.sample_time_s = o.sample_time_s;
  for (int m = 0; m < M; ++m) {
    BranchTrajectory b(o.num_steps, nx_, kMpccInputDim);
    std::copy(x0.begin(), x0.end(), b.state(0));
    for (int i = 0; i < o.num_steps; ++i) {
      std::vector<double> u;
      if (i < o.pinned_steps) {
        u.assign(pinned.begin() + i * kMpccInputDim, pinned.begin() + (i + 1) * kMpccInputDim);
      } else {
        u = route_following_input(std::vector<double>(b.state(i), b.state(i) + nx_), 0.0);
      }
      std::copy(u.begin(), u.end(), b.input(i));
      step_vehicle(config_.loop.planner_model, o, b.state(i), b.input(i), b.state(i + 1));
    }
    plan.branches.push_back(std::move(b));
  }
  for (const ManeuverBranch& mb : scene.maneuvers) {
    plan.maneuver_names.push_back(mb.name);
    plan.weights.push_back(mb.weight);
  }
  return plan;
}

Plan Planner::initial_guess(const std::vector<double>& x0, const std::vector<double>& pinned,
                            const OcpScene& scene) const {
  const OcpOptions& o = config_.ocp;
  const int N = o.num_steps;
  const int k = o.pinned_steps;
  // Steps that have passed since the warm plan's stage 0.
  const int shift = k * warm_age_;
  if (!warm_plan_ || warm_plan_->layout.num_steps != N || warm_plan_->branches[0].nx != nx_ ||
      shift >= N - k) {
    return cold_guess(x0, pinned, scene);
  }
  const Plan& old = *warm_plan_;
  const int M = static_cast<int>(scene.maneuvers.size());
  Plan plan;
  plan.layout = HorizonLayout{N, k, M};
  plan.sample_time_s = o.sample_time_s;
  std::vector<int> source(M);
  for (int m = 0; m < M; ++m) {
    int src = old.preferred_branch();
    for (int j = 0; j < old.num_branches(); ++j) {
      if (old.maneuver_names[j] == scene.maneuvers[m].name) src = j;
    }
    source[m] = src;
    const BranchTrajectory& ob = old.branches[src];
    BranchTrajectory b(N, nx_, kMpccInputDim);
    std::copy(x0.begin(), x0.end(), b.state(0));
    for (int i = 0; i < N; ++i) {
      if (i < k) {
        std::copy_n(pinned.begin() + i * kMpccInputDim, kMpccInputDim, b.input(i));
      } else if (i + shift < N) {
        std::copy_n(ob.input(i + shift), kMpccInputDim, b.input(i));
      } else {
        std::copy_n(ob.input(N - 1), kMpccInputDim, b.input(i));
        b.input(i)[InputIndex::kAccel] = 0.0;
      }
    }
    plan.branches.push_back(std::move(b));
    plan.maneuver_names.push_back(scene.maneuvers[m].name);
    plan.weights.push_back(scene.maneuvers[m].weight);
  }
  // A yield branch that was not in the previous plan starts from a comfortable
  // stop before its line instead of the copied (non-stopping) branch.
  for (int m = 0; m < M; ++m) {
    const ManeuverBranch& mb = scene.maneuvers[m];
    bool existed = false;
    for (const std::string& n : old.maneuver_names) existed = existed || n == mb.name;
    if (existed || !mb.stop_before_s_m) continue;
    BranchTrajectory& b = plan.branches[m];
    for (int i = 0; i < N; ++i) {
      if (i >= k) {
        const double* x = b.state(i);
        const double v = std::max(0.0, x[StateIndex::kV]);
        const double room = *mb.stop_before_s_m - o.standstill_gap_m -
                            (x[StateIndex::s(nx_)] + 0.5 * o.vehicle.length_m);
        const double a = room > 0.1 ? -v * v / (2.0 * room) : -o.ego_stop.decel_mps2;
        b.input(i)[InputIndex::kAccel] =
            std::clamp(a, std::max(o.accel_min_mps2, -v / o.sample_time_s), 0.0);
        b.input(i)[InputIndex::kSDot] = v;
      }
      step_vehicle(config_.loop.planner_model, o, b.state(i), b.input(i), b.state(i + 1));
    }
  }
  // The NLP shares stages 0..2k between the branches (eq:parameters_homotopy_free_planning);
  // give every branch the prefix inputs of the most preferred one, or the
  // shared states would not match the branches' own rollouts (a dynamics
  // violation at 2k that costs Ipopt a wasted first iteration).
  {
    const int ref = plan.preferred_branch();
    for (int m = 0; m < M; ++m) {
      if (m == ref) continue;
      for (int i = k; i < plan.layout.safety_end(); ++i) {
        std::copy_n(plan.branches[ref].input(i), kMpccInputDim, plan.branches[m].input(i));
      }
    }
  }
  // Dynamically consistent warm start: roll the shifted inputs out from x0.
  rollout_plan(config_.loop.planner_model, config_.ocp, &plan);
  // An open-loop rollout can drift far from the previous optimum (the dynamic
  // bicycle in a corner: 10 m/s^2 of lateral acceleration in the guess, and
  // Ipopt then fails). Where it strays by more than kRolloutDriftM, the branch
  // keeps the previous solution's states shifted instead (multiple
  // shooting accepts the small defect at stage k + 1) and rolls out only the
  // last k steps.
  const int ref = plan.preferred_branch();
  for (int m = 0; m < M; ++m) {
    const BranchTrajectory& ob = old.branches[source[m]];
    BranchTrajectory& b = plan.branches[m];
    double drift = 0.0;
    for (int i = k; i + shift <= N; ++i) {
      drift = std::max(drift, std::hypot(b.state(i)[0] - ob.state(i + shift)[0],
                                         b.state(i)[1] - ob.state(i + shift)[1]));
    }
    if (drift <= kRolloutDriftM) continue;
    for (int i = k + 1; i <= N; ++i) {
      if (i + shift <= N) {
        std::copy_n(ob.state(i + shift), nx_, b.state(i));
      } else {
        step_vehicle(config_.loop.planner_model, o, b.state(i - 1), b.input(i - 1), b.state(i));
      }
    }
  }
  for (int m = 0; m < M; ++m) {
    if (m == ref) continue;
    for (int i = k + 1; i <= plan.layout.safety_end(); ++i) {
      std::copy_n(plan.branches[ref].state(i), nx_, plan.branches[m].state(i));
    }
  }
  // Progress s_dot is not part of the vehicle model's rollout: keep s on the
  // route by setting it to the projection of each rolled-out position. The
  // pinned inputs (s_dot included) are fixed in the NLP, so stages 0..k keep
  // the rollout's s.
  for (BranchTrajectory& b : plan.branches) {
    double hint = b.state(k)[StateIndex::s(nx_)];
    for (int i = k + 1; i <= N; ++i) {
      double* x = b.state(i);
      hint = route_->cartesian_to_frenet(x[0], x[1], hint, 10.0).s;
      x[StateIndex::s(nx_)] = hint;
    }
    for (int i = k; i < N; ++i) {
      b.input(i)[InputIndex::kSDot] =
          std::max(0.0, (b.state(i + 1)[StateIndex::s(nx_)] - b.state(i)[StateIndex::s(nx_)]) /
                            o.sample_time_s);
    }
  }
  return plan;
}

ZPlan Planner::make_z_plan(const Plan& plan) const {
  const OcpOptions& o = config_.ocp;
  ZPlan z;
  z.start_index = plan.layout.safety_end();
  const double* x = plan.state(0, z.start_index);
  z.start_s_m = x[StateIndex::s(nx_)];
  z.start_speed_mps = std::max(0.0, x[StateIndex::kV]);
  const double front = z.start_s_m + 0.5 * o.vehicle.length_m;
  z.stop_s_m = stop_position(front, z.start_speed_mps, o.ego_stop);
  z.stop_sigma_m = std::sqrt(stop_position_variance(z.start_speed_mps, o.ego_stop));
  const double a = o.ego_stop.decel_mps2;
  const double t_stop = z.start_speed_mps / a;
  // Drawn every t_s; the sample count is capped so that a wild speed from a
  // failed solve cannot make this loop long (at 40 m/s: 43 samples).
  constexpr double kMaxSamples = 1000.0;
  const double dt = std::max(o.sample_time_s, t_stop / kMaxSamples);
  for (double t = 0.0;; t += dt) {
    const double tt = std::min(t, t_stop);
    const double s = z.start_s_m + z.start_speed_mps * tt - 0.5 * a * tt * tt;
    z.path.push_back(route_->frenet_to_cartesian(s, 0.0));
    if (t >= t_stop) break;
  }
  return z;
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

PlannerStep Planner::replan(double time_s, const std::vector<double>& x0,
                            const std::vector<double>& pinned, const Perception& perception) {
  const auto t0 = Clock::now();
  PlannerStep step;
  step.time_s = time_s;
  step.x0 = x0;
  step.pinned = pinned;
  const OcpOptions& o = config_.ocp;
  if (static_cast<int>(x0.size()) != nx_ ||
      static_cast<int>(pinned.size()) != o.pinned_steps * kMpccInputDim || !all_finite(x0) ||
      !all_finite(pinned)) {
    step.summary.status = SolveStatus::kInvalidProblem;
    step.summary.solver = solver_->name();
    step.summary.message = "measured state or pinned inputs are not finite or have the wrong size";
    step.note = step.summary.message;
    return step;
  }
  // Pinned decelerations past standstill are clipped (the vehicle does not
  // reverse; the simulator and the vehicle stop there too), so the pinned
  // rollout never reaches negative speeds the OCP's bound v >= 0 excludes.
  {
    double v = x0[StateIndex::kV];
    for (int i = 0; i < o.pinned_steps; ++i) {
      double& a = step.pinned[i * kMpccInputDim + InputIndex::kAccel];
      a = std::max(a, -v / o.sample_time_s);
      v = std::max(0.0, v + a * o.sample_time_s);
    }
  }
  const std::vector<double>& pinned_ok = step.pinned;
  step.scene = build_scene(x0, perception, &step.decision);
  // At and near standstill g_cnt contains the braking rollout: feasible by
  // construction. A moving vehicle keeps the configured bounds.
  if (x0[StateIndex::kV] < kNearStandstillMps) {
    step.scene.reference_contouring = braking_reference_contouring(*this, x0, pinned_ok);
  }
  Plan guess = initial_guess(x0, pinned_ok, step.scene);
  OcpProblem problem;
  try {
    problem = build_ocp_problem(config_.loop.planner_model, o, step.scene, {x0, pinned_ok}, guess);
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
  SolverOptions solve_options = config_.solver;
  solve_options.time_budget_s = next_time_budget_s();
  step.time_budget_s = solve_options.time_budget_s;
  step.iteration_budget = solve_options.iteration_budget();
  replanned_ = true;
  step.summary = solver_->solve(*nlp, solve_options, &x);
  step.plan = nlp->solution_plan();
  step.evaluation = evaluate_plan(problem, step.plan);
  step.solved = step.summary.usable();
  step.deadline_missed = step.summary.status == SolveStatus::kTimeLimit;
  if (!step.solved) step.note = "solver: " + std::string(to_string(step.summary.status));
  if (step.solved &&
      step.evaluation.max_violation[static_cast<int>(ConstraintFamily::kDynamics)] > 1e-2) {
    step.solved = false;
    step.note = "rejected: dynamics violated by the returned plan";
  }
  step.z_plan = make_z_plan(step.plan);
  step.min_clearance_m = committed_clearance(step.plan, step.scene);
  if (step.solved) last_plan_ = step.plan;
  // The next warm start: this solution, or the last iterate of a solve that
  // stopped early (time or iteration limit) if it is finite and nearly
  // dynamically consistent; otherwise the older warm start, one replan older.
  const bool stopped_early = step.summary.status == SolveStatus::kTimeLimit ||
                             step.summary.status == SolveStatus::kMaxIterations;
  if (step.solved ||
      (stopped_early && step.plan.num_branches() == problem.layout.num_branches &&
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
  return step;
}

}  // namespace dtmpc
