#include "dtmpc/planner/braking_reference.h"

#include <algorithm>
#include <array>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/route/mpcc.h"

namespace dtmpc {
namespace {

/// The braking rollout as one branch: the pinned inputs, then route_following_input at
/// limits.accel_min_mps2 (clipped at -v / t_s: it stops at standstill and stays there), s
/// following the projection of the position, never backwards and not faster than the s_dot
/// bound: s_{i+1} = s_i + s_dot t_s exactly.
BranchTrajectory braking_rollout(const Planner& planner, const std::vector<double>& x0,
                                 const std::vector<double>& pinned) {
  const RunConfig& config = planner.config();
  const OcpOptions& o = config.ocp;
  const Route& route = planner.route();
  const int nx = planner.state_dim();
  const int nu = Planner::input_dim();
  const int k = o.pinned_steps;
  const int s_index = StateIndex::s(nx);
  BranchTrajectory b(o.num_steps, nx, nu);
  std::copy(x0.begin(), x0.end(), b.state(0));
  for (int i = 0; i < o.num_steps; ++i) {
    const std::vector<double> x(b.state(i), b.state(i) + nx);
    std::vector<double> u;
    if (i < k) {
      u.assign(pinned.begin() + i * nu, pinned.begin() + (i + 1) * nu);
    } else {
      u = planner.route_following_input(x, o.accel_min_mps2);
      u[InputIndex::kSDot] = 0.0;
    }
    double* next = b.state(i + 1);
    step_vehicle(config.loop.planner_model, o, x.data(), u.data(), next);
    if (i >= k) {
      const double foot =
          route.cartesian_to_frenet(next[StateIndex::kX], next[StateIndex::kY], x[s_index], 10.0).s;
      const double s_dot =
          std::clamp((foot - x[s_index]) / o.sample_time_s, 0.0, o.max_progress_mps);
      next[s_index] = x[s_index] + s_dot * o.sample_time_s;
      u[InputIndex::kSDot] = s_dot;
    }
    std::copy(u.begin(), u.end(), b.input(i));
  }
  return b;
}

}  // namespace

Plan braking_reference_plan(const Planner& planner, const std::vector<double>& x0,
                            const std::vector<double>& pinned, const OcpScene& scene) {
  const OcpOptions& o = planner.config().ocp;
  const int M = static_cast<int>(scene.maneuvers.size());
  Plan plan;
  plan.layout = HorizonLayout{o.num_steps, o.pinned_steps, M};
  plan.sample_time_s = o.sample_time_s;
  const BranchTrajectory b = braking_rollout(planner, x0, pinned);
  for (const ManeuverBranch& m : scene.maneuvers) {
    plan.branches.push_back(b);
    plan.maneuver_names.push_back(m.name);
    plan.weights.push_back(m.weight);
  }
  return plan;
}

std::vector<std::array<double, 2>> braking_reference_contouring(const Planner& planner,
                                                                const std::vector<double>& x0,
                                                                const std::vector<double>& pinned) {
  const Route& route = planner.route();
  const int nx = planner.state_dim();
  const BranchTrajectory b = braking_rollout(planner, x0, pinned);
  std::vector<std::array<double, 2>> errors;
  errors.reserve(b.num_steps() + 1);
  for (int i = 0; i <= b.num_steps(); ++i) {
    const double* x = b.state(i);
    const ContouringErrors<double> e = mpcc_errors(x[StateIndex::kX], x[StateIndex::kY],
                                                   route.reference_point(x[StateIndex::s(nx)]));
    errors.push_back({e.e_lon, e.e_lat});
  }
  return errors;
}

}  // namespace dtmpc
