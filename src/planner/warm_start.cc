// The initial guess of each replan (Planner::initial_guess): the previous
// plan shifted by the k * warm_age_ steps that have passed, re-rolled from
// the measured state, or a route-following rollout when there is none
// (Planner::cold_guess).

#include "dtmpc/planner/warm_start.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dtmpc/planner/planner.h"

namespace dtmpc {
namespace {
/// Largest position drift [m] of the rolled-out warm start from the previous
/// solution before the shifted states are used instead.
constexpr double kRolloutDriftM = 1.0;
}  // namespace

void shift_inputs(const BranchTrajectory& old, int shift, const std::vector<double>& pinned, int k,
                  BranchTrajectory* out) {
  const int N = out->num_steps();
  for (int i = 0; i < N; ++i) {
    if (i < k) {
      std::copy_n(pinned.begin() + i * kMpccInputDim, kMpccInputDim, out->input(i));
    } else if (i + shift < N) {
      std::copy_n(old.input(i + shift), kMpccInputDim, out->input(i));
    } else {
      std::copy_n(old.input(N - 1), kMpccInputDim, out->input(i));
      out->input(i)[InputIndex::kAccel] = 0.0;
    }
  }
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

Plan Planner::shifted_plan(const Plan& old, int shift, const std::vector<double>& x0,
                           const std::vector<double>& pinned, const OcpScene& scene,
                           std::vector<int>* source) const {
  const OcpOptions& o = config_.ocp;
  const int N = o.num_steps;
  const int k = o.pinned_steps;
  const int M = static_cast<int>(scene.maneuvers.size());
  Plan plan;
  plan.layout = HorizonLayout{N, k, M};
  plan.sample_time_s = o.sample_time_s;
  source->assign(M, 0);
  for (int m = 0; m < M; ++m) {
    int src = old.preferred_branch();
    for (int j = 0; j < old.num_branches(); ++j) {
      if (old.maneuver_names[j] == scene.maneuvers[m].name) src = j;
    }
    (*source)[m] = src;
    const BranchTrajectory& ob = old.branches[src];
    BranchTrajectory b(N, nx_, kMpccInputDim);
    std::copy(x0.begin(), x0.end(), b.state(0));
    shift_inputs(ob, shift, pinned, k, &b);
    plan.branches.push_back(std::move(b));
    plan.maneuver_names.push_back(scene.maneuvers[m].name);
    plan.weights.push_back(scene.maneuvers[m].weight);
  }
  return plan;
}

// Progress s_dot is not part of the vehicle model's rollout: s stays on the route when it is set to
// the projection of each rolled-out position from k + 1 on, and s_dot to its increments. The
// pinned inputs (s_dot included) are fixed in the NLP, so stages 0..k keep the rollout's s.
void Planner::project_progress(Plan* plan) const {
  const OcpOptions& o = config_.ocp;
  const int N = o.num_steps;
  const int k = o.pinned_steps;
  for (BranchTrajectory& b : plan->branches) {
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
}

Plan Planner::continuation(const Plan& old, int shift, int prefix_branch,
                           const std::vector<double>& x0, const std::vector<double>& pinned,
                           const OcpScene& scene) const {
  const int k = config_.ocp.pinned_steps;
  std::vector<int> source;
  Plan plan = shifted_plan(old, shift, x0, pinned, scene, &source);
  // The committed segment is one input sequence: that of the chosen branch, for every branch.
  const BranchTrajectory& ob = old.branches[prefix_branch];
  for (BranchTrajectory& b : plan.branches) {
    for (int i = k; i < plan.layout.safety_end(); ++i) {
      std::copy_n(ob.input(i + shift), kMpccInputDim, b.input(i));
    }
  }
  rollout_plan(config_.loop.planner_model, config_.ocp, &plan);
  project_progress(&plan);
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
  std::vector<int> source;
  Plan plan = shifted_plan(old, shift, x0, pinned, scene, &source);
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
  project_progress(&plan);
  return plan;
}

}  // namespace dtmpc
