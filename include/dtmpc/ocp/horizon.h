#pragma once
// The receding-horizon parameter layout of paper eq:parameters_planning and
// eq:parameters_homotopy_free_planning, for M maneuver branches.
//
// Support points i = 0..N carry states x_i; inputs u_i (i = 0..N-1) act on
// [t_i, t_{i+1}) (piecewise constant). With k pinned inputs:
//   pinned   : x_0 (measurement), u_0..u_{k-1}, hence x_1..x_k   — fixed
//   C        : u_k..u_{2k-1}, x_{k+1}..x_{2k}                   — shared by all branches
//   C<m>     : u_{2k}..u_{N-1}, x_{2k+1}..x_N                    — one copy per branch m
// M = 1 is the conventional MPC, M = 2 the paper's case (CA, CB); a third
// branch only changes M.

#include <stdexcept>
#include <string>

namespace dtmpc {

enum class Segment {
  kPinned,  ///< fixed: measured or executed while the solve runs
  kShared,  ///< the C segment, executed next, identical for all branches
  kBranch,  ///< per maneuver branch, recalculated at the next replan
};

struct HorizonLayout {
  int num_steps = 60;    ///< N (horizon t_h = N t_s)
  int pinned_steps = 2;  ///< k = ceil(t_pin / t_s)
  int num_branches = 2;  ///< M

  /// Throws std::invalid_argument unless 1 <= k, 2k < N and M >= 1.
  void validate() const {
    if (pinned_steps < 1) throw std::invalid_argument("pinned_steps (k) must be >= 1");
    if (2 * pinned_steps >= num_steps) {
      throw std::invalid_argument(
          "horizon too short: need 2k < N, got k = " + std::to_string(pinned_steps) +
          ", N = " + std::to_string(num_steps));
    }
    if (num_branches < 1) throw std::invalid_argument("num_branches (M) must be >= 1");
  }
  Segment state_segment(int i) const {
    if (i <= pinned_steps) return Segment::kPinned;
    if (i <= 2 * pinned_steps) return Segment::kShared;
    return Segment::kBranch;
  }
  Segment input_segment(int i) const {
    if (i < pinned_steps) return Segment::kPinned;
    if (i < 2 * pinned_steps) return Segment::kShared;
    return Segment::kBranch;
  }
  /// Last support point covered by the safety constraints g_crc and g_chn
  /// (equ:decision_theoretic_opt_probl: i in {0, ..., 2k}).
  int safety_end() const { return 2 * pinned_steps; }
};

}  // namespace dtmpc
