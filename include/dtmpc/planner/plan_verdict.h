#pragma once
// The verdict on a candidate plan of one replan: may its committed segment be executed?
// (paper Section V-A, equ:decision_theoretic_opt_probl). Judged with the OCP's own rows
// (the same blocks the shared evaluator evaluates), on what execution depends on: the inputs
// k..2k-1 that are committed next and the support points 0..2k that the safety rows g_crc
// (eq:collision_ellipse) and g_chn (the Z-plan chance constraints of Section IV-C) cover.
//
// The rows the plan cannot change are not held against it. Support points 0..k follow from the
// measured state and the pinned inputs alone. On k+1..2k a safety row (g_crc, g_chn) may still
// be violated when the violation is inherited from the start state:
//   (a) the braking reference — the pinned inputs, then the strongest deceleration the OCP allows
//       (limits.accel_min_mps2) along the route (planner/braking_reference.h) — violates that row
//       at that support point at least as much: for the stop-position rows of g_chn (follow
//       drive, visibility, yield) stronger braking always lowers the stop position, so no plan
//       can do better there; or
//   (b) the violation is no larger than the plan's own violation of the same row at every
//       earlier support point from k on (the plan does not go deeper: it is on its way out, e.g.
//       an object that is already inside the enlarged ellipse beside the ego).
// A chance row's violation is its value in metres. A g_crc violation of one object is measured
// by the ego's capsule (safety/collision_ellipse.h, capsule_ellipse_distance): 1 - D of the
// capsule whenever one of the three circle rows is violated. The three circles' own D rise and
// fall as the ego drives past an object at a constant lateral offset (each circle in turn comes
// abeam); the capsule's does not, so (b) lets the ego drive on past an object whose ellipse it is
// already in, as long as it does not get closer.
// Everything else is a reason to reject: a violation of such a row beyond both, the dynamics
// h_dyn violated by more than kDynamicsTolerance anywhere (a plan must be a trajectory of the
// model), the lateral acceleration g_acc of the committed inputs violated by more than
// kHardRowTolerance. The corridor g_cnt (a driving objective of MPCC, soft near the start
// because the measured state may lie outside it) and the rows beyond 2k (the branches' maneuver
// rows) do not decide: the paper constrains obstacle avoidance only up to 2k, and a later replan
// re-plans the rest.
//
// Why this keeps the paper's guarantee: the chance rows at support point i bound the stop
// position of the Z-plan that starts at i. A plan accepted under (a) or (b) leaves the ego at 2k
// with a Z-plan no less feasible than that of the braking reference, or than at k — and the
// fallback when the plan is rejected is itself no better than those (it brakes from k). Where the
// start state satisfies the rows (the normal case) both allowances are zero and the verdict is
// the paper's: every safety row holds on 0..2k.

#include <string>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/ocp/trajectory.h"

namespace dtmpc {

/// Largest dynamics defect [natural units of the state] of an accepted plan (a plan must be a
/// trajectory of the model; Ipopt's own constraint tolerance is far below).
inline constexpr double kDynamicsTolerance = 1e-2;
/// Largest violation of a hard row of the committed inputs (g_acc [m/s^2]).
inline constexpr double kHardRowTolerance = 1e-2;
/// Slack of the comparisons of a safety row against its allowance: g_chn [m], g_crc (1 - D);
/// the order of the solver's constraint tolerance after its scaling.
inline constexpr double kSafetyRowTolerance = 1e-3;

struct PlanVerdict {
  bool accepted = false;
  /// Why the plan is rejected (the row, support point and values), empty when accepted.
  std::string reason;
  /// The largest safety-row violation on k+1..2k that was let pass as inherited (0: none).
  double inherited_violation = 0.0;
};

/// Judges `plan` for `problem`, built from `scene`, as described above; `braking_reference` is
/// the braking reference of the same replan (braking_reference_plan()). Both must match the
/// problem's layout.
PlanVerdict judge_plan(const OcpProblem& problem, const OcpScene& scene, const Plan& plan,
                       const Plan& braking_reference);

}  // namespace dtmpc
