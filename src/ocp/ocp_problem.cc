#include "dtmpc/ocp/ocp_problem.h"

#include <cmath>
#include <stdexcept>

#include "dtmpc/vehicle/models.h"

namespace dtmpc {
namespace internal {
OcpProblem build_point_mass(const OcpOptions&, const OcpScene&, const OcpInitialState&,
                            const Plan&);
OcpProblem build_kinematic(const OcpOptions&, const OcpScene&, const OcpInitialState&, const Plan&);
OcpProblem build_linear_kinematic(const OcpOptions&, const OcpScene&, const OcpInitialState&,
                                  const Plan&);
OcpProblem build_dynamic(const OcpOptions&, const OcpScene&, const OcpInitialState&, const Plan&);
void rollout_point_mass(const OcpOptions&, Plan*);
void rollout_kinematic(const OcpOptions&, Plan*);
void rollout_linear_kinematic(const OcpOptions&, Plan*);
void rollout_dynamic(const OcpOptions&, Plan*);
}  // namespace internal

int mpcc_state_dim(VehicleModelKind kind) { return kind == VehicleModelKind::kDynamic ? 7 : 5; }

std::string_view to_string(CostFamily f) {
  switch (f) {
    case CostFamily::kDrive:
      return "drive";
    case CostFamily::kComfort:
      return "comfort";
    case CostFamily::kCollision:
      return "collision";
    case CostFamily::kMpcc:
      return "mpcc";
    case CostFamily::kRegularization:
      return "regularization";
  }
  return "unknown";
}

std::string_view to_string(ConstraintFamily f) {
  switch (f) {
    case ConstraintFamily::kDynamics:
      return "dynamics";
    case ConstraintFamily::kAcceleration:
      return "acceleration";
    case ConstraintFamily::kContouring:
      return "contouring";
    case ConstraintFamily::kCollision:
      return "collision";
    case ConstraintFamily::kChance:
      return "chance";
    case ConstraintFamily::kManeuver:
      return "maneuver";
  }
  return "unknown";
}

void OcpProblem::load_plan(const Plan& plan) { storage = storage_from_plan(plan); }

OcpProblem::Storage OcpProblem::storage_from_plan(const Plan& plan) const {
  Storage out(storage.size(), 0.0);
  if (plan.num_branches() != layout.num_branches) {
    throw std::invalid_argument("plan has a different number of branches than the OCP");
  }
  for (int m = 0; m < layout.num_branches; ++m) {
    const BranchTrajectory& b = plan.branches[m];
    if (b.nx != nx || b.nu != nu || b.num_steps() != layout.num_steps) {
      throw std::invalid_argument("plan branch does not match the OCP dimensions");
    }
    std::copy(b.states.begin(), b.states.end(), out.begin() + state_offset(m, 0));
    std::copy(b.inputs.begin(), b.inputs.end(), out.begin() + input_offset(m, 0));
  }
  return out;
}

Plan OcpProblem::to_plan(const std::vector<double>& values) const {
  Plan plan;
  plan.layout = layout;
  plan.sample_time_s = options.sample_time_s;
  plan.maneuver_names = maneuver_names;
  plan.weights = weights;
  for (int m = 0; m < layout.num_branches; ++m) {
    BranchTrajectory b(layout.num_steps, nx, nu);
    std::copy_n(values.begin() + state_offset(m, 0), b.states.size(), b.states.begin());
    std::copy_n(values.begin() + input_offset(m, 0), b.inputs.size(), b.inputs.begin());
    plan.branches.push_back(std::move(b));
  }
  return plan;
}

OcpProblem build_ocp_problem(VehicleModelKind model, const OcpOptions& options,
                             const OcpScene& scene, const OcpInitialState& initial,
                             const Plan& initial_guess) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("OCP options: " + error);
  switch (model) {
    case VehicleModelKind::kPointMass:
      return internal::build_point_mass(options, scene, initial, initial_guess);
    case VehicleModelKind::kKinematic:
      return internal::build_kinematic(options, scene, initial, initial_guess);
    case VehicleModelKind::kLinearKinematic:
      return internal::build_linear_kinematic(options, scene, initial, initial_guess);
    case VehicleModelKind::kDynamic:
      return internal::build_dynamic(options, scene, initial, initial_guess);
  }
  throw std::invalid_argument("unknown vehicle model");
}

void variable_storage_csr(const OcpProblem& p, std::vector<int>* begin, std::vector<int>* offsets) {
  std::vector<int> count(p.num_variables, 0);
  for (int v : p.variable_id) {
    if (v >= 0) ++count[v];
  }
  begin->assign(p.num_variables + 1, 0);
  for (int v = 0; v < p.num_variables; ++v) (*begin)[v + 1] = (*begin)[v] + count[v];
  offsets->resize(begin->back());
  std::vector<int> fill(begin->begin(), begin->end() - 1);
  for (int off = 0; off < static_cast<int>(p.variable_id.size()); ++off) {
    const int v = p.variable_id[off];
    if (v >= 0) (*offsets)[fill[v]++] = off;
  }
}

void rollout_plan(VehicleModelKind model, const OcpOptions& options, Plan* plan) {
  switch (model) {
    case VehicleModelKind::kPointMass:
      return internal::rollout_point_mass(options, plan);
    case VehicleModelKind::kKinematic:
      return internal::rollout_kinematic(options, plan);
    case VehicleModelKind::kLinearKinematic:
      return internal::rollout_linear_kinematic(options, plan);
    case VehicleModelKind::kDynamic:
      return internal::rollout_dynamic(options, plan);
  }
}

void step_vehicle(VehicleModelKind model, const OcpOptions& o, const double* x, const double* u,
                  double* x_next) {
  auto run = [&](auto base) {
    Mpcc<decltype(base)> m;
    m.base.params = o.vehicle;
    integrate(m, o.integrator, o.substeps, x, u, o.sample_time_s, x_next);
  };
  switch (model) {
    case VehicleModelKind::kPointMass:
      return run(PointMass{});
    case VehicleModelKind::kKinematic:
    case VehicleModelKind::kLinearKinematic:
      return run(KinematicBicycle{});
    case VehicleModelKind::kDynamic:
      return run(DynamicBicycle{});
  }
}

bool OcpOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(sample_time_s > 0.0) || !std::isfinite(sample_time_s))
    return fail("sample_time_s must be > 0");
  if (num_steps < 3) return fail("num_steps must be >= 3");
  if (pinned_steps < 1 || 2 * pinned_steps >= num_steps) {
    return fail("pinned_steps must satisfy 1 <= k and 2k < num_steps");
  }
  if (substeps < 1) return fail("substeps must be >= 1");
  std::string veh;
  if (!vehicle.IsValid(&veh)) return fail("vehicle." + veh);
  if (!(accel_min_mps2 < 0.0 && accel_max_mps2 > 0.0)) {
    return fail("accel_min_mps2 must be < 0 and accel_max_mps2 > 0");
  }
  if (!(lat_accel_max_mps2 > 0.0)) return fail("lat_accel_max_mps2 must be > 0");
  if (!(corridor_half_width_m > 0.0)) return fail("corridor_half_width_m must be > 0");
  if (!(max_lag_m > 0.0)) return fail("max_lag_m must be > 0");
  if (!(max_progress_mps > 0.0)) return fail("max_progress_mps must be > 0");
  if (!(risk_alpha > 0.0 && risk_alpha < 0.5)) return fail("risk_alpha must lie in (0, 0.5)");
  if (!(standstill_gap_m >= 0.0)) return fail("standstill_gap_m must be >= 0");
  if (!(ego_stop.decel_mps2 > 0.0)) return fail("ego_stop.decel_mps2 must be > 0");
  if (!(ego_stop.sigma_s_m >= 0.0 && ego_stop.sigma_v_mps >= 0.0 &&
        ego_stop.sigma_decel_mps2 >= 0.0)) {
    return fail("ego_stop sigmas must be >= 0");
  }
  if (!(collision_weight >= 0.0)) return fail("collision_weight must be >= 0");
  if (!(collision_sigma_floor_m > 0.0)) return fail("collision_sigma_floor_m must be > 0");
  if (!(safety_slack_weight > 0.0)) return fail("safety_slack_weight must be > 0");
  if (!(ellipse_epsilon_m >= 0.0)) return fail("ellipse_epsilon_m must be >= 0");
  return true;
}

}  // namespace dtmpc
