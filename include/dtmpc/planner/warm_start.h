#pragma once
// The receding-horizon shift of the warm start (paper Section V-A,
// eq:parameters_planning): after `shift` steps have executed, input i of the
// new guess is input i + shift of the previous plan. Planner::initial_guess
// shifts the last usable plan by k * (replans since it was computed) and then
// rolls the inputs out from the measured state (src/planner/warm_start.cc).

#include <vector>

#include "dtmpc/ocp/trajectory.h"

namespace dtmpc {

/// The inputs of a warm-start branch `out` (N steps, nu = 3, {delta, a, s_dot}) from the
/// previous plan's branch `old` (same N) shifted by `shift` steps:
///   i <  k:                the pinned inputs (k rows of `pinned`, executing during the solve),
///   k <= i < N - shift:    old input i + shift,
///   i >= N - shift:        old input N - 1 with a = 0 (hold the last steering and progress).
/// Preconditions: 0 <= shift < N - k, `pinned` holds k * nu values. Only the inputs of `out`
/// change.
void shift_inputs(const BranchTrajectory& old, int shift, const std::vector<double>& pinned, int k,
                  BranchTrajectory* out);

}  // namespace dtmpc
