#pragma once
// Plans: per-branch state and input sequences over the horizon.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/ocp/horizon.h"

namespace dtmpc {

/// States x_0..x_N (nx each) and inputs u_0..u_{N-1} (nu each) of one branch,
/// stored contiguously, row per support point.
struct BranchTrajectory {
  int nx = 0;
  int nu = 0;
  std::vector<double> states;  ///< (N + 1) * nx
  std::vector<double> inputs;  ///< N * nu

  BranchTrajectory() = default;
  BranchTrajectory(int num_steps, int state_dim, int input_dim)
      : nx(state_dim),
        nu(input_dim),
        states(static_cast<size_t>(num_steps + 1) * state_dim, 0.0),
        inputs(static_cast<size_t>(num_steps) * input_dim, 0.0) {}

  int num_steps() const { return nu == 0 ? 0 : static_cast<int>(inputs.size()) / nu; }
  double* state(int i) { return states.data() + static_cast<size_t>(i) * nx; }
  const double* state(int i) const { return states.data() + static_cast<size_t>(i) * nx; }
  double* input(int i) { return inputs.data() + static_cast<size_t>(i) * nu; }
  const double* input(int i) const { return inputs.data() + static_cast<size_t>(i) * nu; }
};

/// A multi-branch plan with its layout and the maneuver each branch follows.
struct Plan {
  HorizonLayout layout;
  double sample_time_s = 0.1;
  std::vector<BranchTrajectory> branches;  ///< M, identical on the pinned and shared segments
  std::vector<std::string> maneuver_names;
  std::vector<double> weights;  ///< w_m, summing to 1

  int num_branches() const { return static_cast<int>(branches.size()); }
  const double* state(int branch, int i) const { return branches[branch].state(i); }
  const double* input(int branch, int i) const { return branches[branch].input(i); }
  double* state(int branch, int i) { return branches[branch].state(i); }
  double* input(int branch, int i) { return branches[branch].input(i); }
  /// Index of the branch with the largest weight (the first on ties).
  int preferred_branch() const {
    int best = 0;
    for (int m = 1; m < num_branches(); ++m) {
      if (weights[m] > weights[best]) best = m;
    }
    return best;
  }
};

}  // namespace dtmpc
