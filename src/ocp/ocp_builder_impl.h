#pragma once
// Model-generic construction of OcpProblem; instantiated once per vehicle
// model in ocp_builder_<model>.cc (separate translation units keep the
// Jet-heavy template instantiations parallel and incremental).

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/term_blocks.h"
#include "dtmpc/ocp/terms.h"
#include "dtmpc/ocp/weighted_cost.h"
#include "dtmpc/uncertainty/projection.h"
#include "dtmpc/uncertainty/quantile.h"
#include "dtmpc/vehicle/models.h"

namespace dtmpc::internal {

/// Stages after the safety horizon 2k on which g_cnt stays soft (see the
/// state-stage loop of the builder).
inline constexpr int kSoftContouringStagesAfterSafety = 5;

/// The model used at one support point. Nonlinear models are the same
/// everywhere; the linear kinematic model is linearised about the initial
/// guess of that support point.
template <class Model>
Model stage_model(const Model& model, const double* /*x*/, const double* /*u*/) {
  return model;
}
template <>
inline Mpcc<LinearKinematicBicycle> stage_model(const Mpcc<LinearKinematicBicycle>& model,
                                                const double* x, const double* u) {
  Mpcc<LinearKinematicBicycle> m = model;
  m.base.linearize(x, u);
  return m;
}

template <class Model>
void rollout_typed(const Model& model, const OcpOptions& o, Plan* plan) {
  for (BranchTrajectory& b : plan->branches) {
    for (int i = 0; i < b.num_steps(); ++i) {
      const Model m = stage_model(model, b.state(i), b.input(i));
      integrate(m, o.integrator, o.substeps, b.state(i), b.input(i), o.sample_time_s,
                b.state(i + 1));
    }
  }
}

template <class Model>
OcpProblem build_typed(const Model& model, VehicleModelKind kind, const OcpOptions& o,
                       const OcpScene& scene, const OcpInitialState& initial, const Plan& guess) {
  constexpr int nx = Model::kStateDim;
  constexpr int nu = Model::kInputDim;
  constexpr int kS = Model::kS;
  static_assert(kS == StateIndex::s(nx), "s is the last MPCC state of every model");
  constexpr int kSDot = Model::kSDot;
  if (!scene.route || scene.route->empty()) throw std::invalid_argument("OCP scene has no route");
  const int M = static_cast<int>(scene.maneuvers.size());
  if (M < 1) throw std::invalid_argument("OCP scene has no maneuver branch");
  OcpProblem p;
  p.options = o;
  p.model = kind;
  p.nx = nx;
  p.nu = nu;
  p.layout = HorizonLayout{o.num_steps, o.pinned_steps, M};
  p.layout.validate();
  const int N = p.layout.num_steps;
  const int k = p.layout.pinned_steps;
  if (static_cast<int>(initial.x0.size()) != nx) {
    throw std::invalid_argument("OCP initial state has " + std::to_string(initial.x0.size()) +
                                " entries, the model needs " + std::to_string(nx));
  }
  if (static_cast<int>(initial.pinned.size()) != k * nu) {
    throw std::invalid_argument("OCP needs " + std::to_string(k * nu) +
                                " pinned input values, got " +
                                std::to_string(initial.pinned.size()));
  }
  if (guess.num_branches() != M || guess.layout.num_steps != N || guess.branches[0].nx != nx ||
      guess.branches[0].nu != nu) {
    throw std::invalid_argument(
        "OCP initial guess does not match the layout (branches, N, nx, nu)");
  }
  // w_m of eq:parameters_homotopy_free_planning_cost; each cost term below
  // carries maneuver_weight(p.weights, its branch) (ocp/weighted_cost.h).
  p.weights = normalized_maneuver_weights(scene.maneuvers);
  for (const ManeuverBranch& b : scene.maneuvers) p.maneuver_names.push_back(b.name);

  // Plan storage: the guess, with x_0 and the pinned inputs imposed and the
  // pinned states x_1..x_k rolled out from them (shared by all branches).
  p.storage.assign(p.storage_size(), 0.0);
  p.load_plan(guess);
  for (int m = 0; m < M; ++m) {
    std::copy(initial.x0.begin(), initial.x0.end(), p.storage.begin() + p.state_offset(m, 0));
    for (int i = 0; i < k; ++i) {
      std::copy_n(initial.pinned.begin() + i * nu, nu, p.storage.begin() + p.input_offset(m, i));
    }
  }
  auto at = [&](int offset) { return p.storage.data() + offset; };
  for (int i = 0; i < k; ++i) {
    const Model mi = stage_model(model, at(p.state_offset(0, i)), at(p.input_offset(0, i)));
    integrate(mi, o.integrator, o.substeps, at(p.state_offset(0, i)), at(p.input_offset(0, i)),
              o.sample_time_s, at(p.state_offset(0, i + 1)));
    for (int m = 1; m < M; ++m) {
      std::copy_n(at(p.state_offset(0, i + 1)), nx, at(p.state_offset(m, i + 1)));
    }
  }
  // Shared segment: every branch starts from the values of branch 0.
  for (int m = 1; m < M; ++m) {
    for (int i = k + 1; i <= 2 * k; ++i)
      std::copy_n(at(p.state_offset(0, i)), nx, at(p.state_offset(m, i)));
    for (int i = k; i < 2 * k; ++i)
      std::copy_n(at(p.input_offset(0, i)), nu, at(p.input_offset(m, i)));
  }

  // Decision variables: shared segment first, then each branch, stage by stage.
  p.variable_id.assign(p.storage_size(), -1);
  int next = 0;
  // Marks entries offset0 + m * stride + c (branches first..last) as one variable each c.
  auto add_var = [&](int offset0, int count, int first_branch, int last_branch, int stride,
                     const double* lo, const double* hi) {
    for (int c = 0; c < count; ++c) {
      for (int m = first_branch; m <= last_branch; ++m)
        p.variable_id[offset0 + m * stride + c] = next;
      p.variable_lower.push_back(lo[c]);
      p.variable_upper.push_back(hi[c]);
      ++next;
    }
  };
  double x_lo[nx], x_hi[nx], u_lo[nu], u_hi[nu];
  for (int c = 0; c < nx; ++c) {
    x_lo[c] = -kInfinity;
    x_hi[c] = kInfinity;
  }
  x_lo[StateIndex::kV] = 0.0;  // no reversing
  u_lo[InputIndex::kDelta] = -o.vehicle.max_steer_rad;
  u_hi[InputIndex::kDelta] = o.vehicle.max_steer_rad;
  u_lo[InputIndex::kAccel] = o.accel_min_mps2;
  u_hi[InputIndex::kAccel] = o.accel_max_mps2;
  u_lo[kSDot] = 0.0;
  u_hi[kSDot] = o.max_progress_mps;
  const int stride = p.branch_stride();
  for (int i = k; i < 2 * k; ++i) {
    add_var(p.input_offset(0, i), nu, 0, M - 1, stride, u_lo, u_hi);
    add_var(p.state_offset(0, i + 1), nx, 0, M - 1, stride, x_lo, x_hi);
  }
  for (int m = 0; m < M; ++m) {
    for (int i = 2 * k; i < N; ++i) {
      add_var(p.input_offset(0, i), nu, m, m, stride, u_lo, u_hi);
      add_var(p.state_offset(0, i + 1), nx, m, m, stride, x_lo, x_hi);
    }
  }
  p.num_variables = next;

  const Route* route = scene.route.get();
  DriveCost drive{scene.speed_limit_mps, o.drive.desired_speed_fraction, o.drive.weight};
  if (scene.desired_speed_mps && scene.speed_limit_mps > 0.0) {
    drive.desired_speed_fraction = *scene.desired_speed_mps / scene.speed_limit_mps;
  }
  const double quantile = chance_quantile(o.risk_alpha);
  const double dt = o.sample_time_s;
  const VehicleParams& veh = o.vehicle;
  auto state_src = [&](int b, int i, std::initializer_list<int> comps) {
    std::vector<int> src;
    for (int c : comps) src.push_back(p.state_offset(b, i) + c);
    return src;
  };
  auto add_cost = [&](auto functor, std::vector<int> src, double weight, CostFamily family,
                      int branch, int stage) {
    CostTerm t;
    t.block = make_block(std::move(functor));
    t.sources = std::move(src);
    t.weight = weight;
    t.family = family;
    t.branch = branch;
    t.stage = stage;
    p.costs.push_back(std::move(t));
  };
  auto add_constraint = [&](auto functor, std::vector<int> src, std::vector<double> lo,
                            std::vector<double> hi, ConstraintFamily family, bool soft, int branch,
                            int stage, std::string label) {
    ConstraintTerm t;
    t.block = make_block(std::move(functor));
    t.sources = std::move(src);
    t.lower = std::move(lo);
    t.upper = std::move(hi);
    t.family = family;
    t.soft = soft;
    t.branch = branch;
    t.stage = stage;
    t.label = std::move(label);
    p.constraints.push_back(std::move(t));
  };

  // Input stages i = 0..N-1: dynamics, lateral acceleration, comfort, steering rate.
  for (int i = 0; i < N; ++i) {
    const bool shared = p.layout.input_segment(i) != Segment::kBranch;
    for (int m = 0; m < (shared ? 1 : M); ++m) {
      const int b = shared ? -1 : m;
      const int sb = shared ? 0 : m;
      const Model mi = stage_model(model, at(p.state_offset(sb, i)), at(p.input_offset(sb, i)));
      std::vector<int> xu;
      for (int c = 0; c < nx; ++c) xu.push_back(p.state_offset(sb, i) + c);
      for (int c = 0; c < nu; ++c) xu.push_back(p.input_offset(sb, i) + c);
      std::vector<int> dyn = xu;
      for (int c = 0; c < nx; ++c) dyn.push_back(p.state_offset(sb, i + 1) + c);
      add_constraint(terms::Dynamics<Model>{mi, o.integrator, o.substeps, dt}, dyn,
                     std::vector<double>(nx, 0.0), std::vector<double>(nx, 0.0),
                     ConstraintFamily::kDynamics, false, b, i, "dynamics");
      add_constraint(terms::LateralAcceleration<Model>{mi}, xu, {-o.lat_accel_max_mps2},
                     {o.lat_accel_max_mps2}, ConstraintFamily::kAcceleration, false, b, i,
                     "lateral_acceleration");
      std::vector<int> comfort = xu;
      // The jerk of u_i against u_{i-1}; u_0 and, after a fallback, u_k have none (their own
      // acceleration stands in for the previous one: OcpInitialState::pinned_from_plan).
      const bool no_previous = i == 0 || (i == k && !initial.pinned_from_plan);
      comfort.push_back(p.input_offset(sb, no_previous ? i : i - 1) + InputIndex::kAccel);
      const double w = maneuver_weight(p.weights, b);
      add_cost(terms::Comfort<Model>{mi, o.comfort, dt}, comfort, w, CostFamily::kComfort, b, i);
      add_cost(terms::SteeringRate{o.steering_rate_weight, dt},
               {p.input_offset(sb, i) + InputIndex::kDelta,
                p.input_offset(sb, std::max(i - 1, 0)) + InputIndex::kDelta},
               w, CostFamily::kRegularization, b, i);
    }
  }
  terms::ChanceConstraint chance_base;
  chance_base.route = route;
  chance_base.ego = o.ego_stop;
  chance_base.ego_half_length_m = 0.5 * veh.length_m;
  chance_base.standstill_gap_m = o.standstill_gap_m;
  chance_base.quantile = quantile;
  // eq:chance_constraints_braking_delta: the worst case is the lead braking
  // fully right now, so its stop position comes from its current (measured)
  // state for every support point; a plan that satisfies it stays feasible at
  // the next replan whatever the lead does.
  // `at` is the support point whose prediction stands for "now": 0 for the
  // shared prefix; for a branch support point i it is i - 2k, the replan that
  // will have i at the end of its prefix.
  auto follow_constraint = [&](const ObjectPrediction& ob, int at) {
    const ObjectPrediction::Sample& now = ob.samples.at(at);
    terms::ChanceConstraint c = chance_base;
    c.kind = terms::ChanceConstraint::Kind::kFollow;
    c.threshold_s_m = now.s_m - 0.5 * ob.length_m;
    c.lead_speed_mps = std::max(0.0, now.speed_along_mps);
    c.lead = ob.stop;
    c.lead.sigma_s_m = std::sqrt(now.variance_lon_m2);
    return c;
  };

  // State stages i = 1..N: contouring bounds, drive, MPCC and collision costs.
  // g_cnt is soft (exact-penalty slack) on 1..2k + kSoftContouringStagesAfterSafety:
  // the measured state may lie outside the corridor (localization noise, a
  // swerve), and those stages cannot be steered back in time. Later stages are
  // hard rows: every slack costs the KKT system two variables and Ipopt an
  // extra inequality slack, which on N = 60 with two branches was ~30 % of
  // the linear-solver time.
  for (int i = 1; i <= N; ++i) {
    const bool shared = p.layout.state_segment(i) != Segment::kBranch;
    for (int m = 0; m < (shared ? 1 : M); ++m) {
      const int b = shared ? -1 : m;
      const int sb = shared ? 0 : m;
      const double w = maneuver_weight(p.weights, b);
      // Widened where a feasible reference lies outside (OcpScene::reference_contouring).
      std::array<double, 2> lateral = {-o.corridor_half_width_m, o.corridor_half_width_m};
      std::array<double, 2> lag = {-o.max_lag_m, o.max_lag_m};
      if (i < static_cast<int>(scene.reference_contouring.size())) {
        lateral =
            widened_contouring_bounds(o.corridor_half_width_m, scene.reference_contouring[i][0]);
        lag = widened_contouring_bounds(o.max_lag_m, scene.reference_contouring[i][1]);
      }
      add_constraint(terms::Contouring{route},
                     state_src(sb, i, {StateIndex::kX, StateIndex::kY, kS}), {lateral[0], lag[0]},
                     {lateral[1], lag[1]}, ConstraintFamily::kContouring,
                     i <= 2 * k + kSoftContouringStagesAfterSafety, b, i, "contouring");
      add_cost(terms::Drive{drive}, state_src(sb, i, {StateIndex::kV}), w, CostFamily::kDrive, b,
               i);
      std::vector<int> mp = state_src(sb, i, {StateIndex::kX, StateIndex::kY, kS});
      mp.push_back(p.input_offset(sb, i - 1) + kSDot);
      MpccCost mpcc = o.mpcc;
      mpcc.desired_progress_mps = drive.desired_speed_mps();  // progress at v_des
      add_cost(terms::Mpcc{route, mpcc}, mp, w, CostFamily::kMpcc, b, i);
    }
    // Maneuver constraints beyond the shared prefix: a branch keeps its
    // maneuver's stop constraint on every support point, as the Z-plan chance
    // constraint the prefix has on 0..2k: a yield branch before its merge
    // point, a branch that considers an in-lane object real behind that
    // object's stop position as predicted for the replan that will have this
    // support point at the end of its prefix. Each branch thereby anticipates
    // the constraint its continuation meets in later replans.
    if (p.layout.state_segment(i) == Segment::kBranch) {
      for (int m = 0; m < M; ++m) {
        const std::vector<int> lon_m =
            state_src(m, i, {StateIndex::kX, StateIndex::kY, kS, StateIndex::kV});
        if (scene.maneuvers[m].stop_before_s_m) {
          terms::ChanceConstraint c = chance_base;
          c.kind = terms::ChanceConstraint::Kind::kYield;
          c.threshold_s_m = *scene.maneuvers[m].stop_before_s_m;
          add_constraint(c, lon_m, {-kInfinity}, {0.0}, ConstraintFamily::kManeuver, true, m, i,
                         "yield");
        }
        const int at = i - p.layout.safety_end();
        for (int idx : scene.maneuvers[m].cost_objects) {
          const ObjectPrediction& ob = scene.objects.at(idx);
          if (!ob.samples.at(at).follow) continue;
          add_constraint(follow_constraint(ob, at), lon_m, {-kInfinity}, {0.0},
                         ConstraintFamily::kManeuver, true, m, i, "follow:" + ob.id);
        }
      }
    }
    // J_coll differs per branch (each maneuver considers its own objects).
    for (int m = 0; m < M; ++m) {
      terms::CollisionCost cc{route, {}, o.collision_weight};
      for (int idx : scene.maneuvers[m].cost_objects) {
        const ObjectPrediction& ob = scene.objects.at(idx);
        const ObjectPrediction::Sample& smp = ob.samples.at(i);
        if (!smp.near_route) continue;
        const double floor2 = o.collision_sigma_floor_m * o.collision_sigma_floor_m;
        cc.objects.push_back({smp.s_m, smp.d_m, smp.variance_lon_m2 + floor2,
                              smp.variance_lat_m2 + floor2, 0.5 * (veh.length_m + ob.length_m),
                              0.5 * (veh.width_m + ob.width_m), smp.follow, o.standstill_gap_m});
      }
      if (cc.objects.empty()) continue;
      add_cost(std::move(cc), state_src(m, i, {StateIndex::kX, StateIndex::kY, kS}),
               maneuver_weight(p.weights, m), CostFamily::kCollision, m, i);
    }
  }
  // Safety constraints on 0..2k (shared): g_crc and g_chn, with slacks.
  const EgoCircles circles = EgoCircles::covering(veh.length_m, veh.width_m);
  for (int i = 0; i <= p.layout.safety_end(); ++i) {
    const std::vector<int> pose =
        state_src(0, i, {StateIndex::kX, StateIndex::kY, StateIndex::kPsi});
    const std::vector<int> lon =
        state_src(0, i, {StateIndex::kX, StateIndex::kY, kS, StateIndex::kV});
    const terms::ChanceConstraint& base = chance_base;
    for (int idx : scene.safety_objects) {
      const ObjectPrediction& ob = scene.objects.at(idx);
      const ObjectPrediction::Sample& smp = ob.samples.at(i);
      add_constraint(
          terms::CircleEllipse{circles, occupancy_ellipse(ob, smp, quantile), o.ellipse_epsilon_m},
          pose, std::vector<double>(3, -kInfinity), std::vector<double>(3, 0.0),
          ConstraintFamily::kCollision, true, -1, i, "crc:" + ob.id);
      if (ob.samples.front().follow) {
        const terms::ChanceConstraint c = follow_constraint(ob, 0);
        add_constraint(c, lon, {-kInfinity}, {0.0}, ConstraintFamily::kChance, true, -1, i,
                       "follow:" + ob.id);
      }
    }
    if (scene.visible_until_s) {
      terms::ChanceConstraint c = base;
      c.kind = terms::ChanceConstraint::Kind::kVisibility;
      c.threshold_s_m = *scene.visible_until_s;
      add_constraint(c, lon, {-kInfinity}, {0.0}, ConstraintFamily::kChance, true, -1, i,
                     "visibility");
    }
    if (scene.yield_stop_s) {
      terms::ChanceConstraint c = base;
      c.kind = terms::ChanceConstraint::Kind::kYield;
      c.threshold_s_m = *scene.yield_stop_s;
      add_constraint(c, lon, {-kInfinity}, {0.0}, ConstraintFamily::kChance, true, -1, i, "yield");
    }
  }
  return p;
}

}  // namespace dtmpc::internal
