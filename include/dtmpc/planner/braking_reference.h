#pragma once
// A trajectory that meets every hard row of the replanning OCP, so that the
// contouring bounds g_cnt (equ:decision_theoretic_opt_probl, Section V-D)
// can be widened to contain it and the NLP is feasible by construction.
//
// Why: g_cnt holds the route-normal offset e_lon (eq:mpcc_error_lon) within
// limits.corridor_half_width_m and the lag e_lat (eq:mpcc_error_lat) within
// limits.max_lag_m, as hard rows after support point 2k + 5. A vehicle at
// standstill cannot change its lateral offset (it needs to roll forward to
// turn), and it does not reverse: when measurement noise (or the way it
// stopped) puts its offset outside the corridor, no plan can satisfy those
// rows and Ipopt ends the replan as infeasible (follow_drive, seeds 11-13,
// behind the stopped lead). The same holds for a vehicle that is too slow to
// steer back before it stops.
//
// The reference is the braking rollout from the measured state: the pinned
// inputs, then the strongest deceleration the OCP allows (limits.accel_min_mps2)
// until standstill with route-following steering, progress s_dot keeping s
// at the projection of the position (lag ~ 0). It meets the dynamics exactly
// (the OCP's own integration), the input bounds, v >= 0, s_dot >= 0, and
// a_lat ~ 0 at the low speeds where the widening matters. The planner widens
// the bounds only at and near standstill (a measured speed below
// kNearStandstillMps): a moving vehicle keeps the paper's bounds, even where
// its braking rollout would leave the corridor (it can steer back instead).

#include <array>
#include <vector>

#include "dtmpc/ocp/trajectory.h"

namespace dtmpc {

class Planner;
struct OcpScene;

/// Measured speeds below this are "at or near standstill" [m/s] (walking
/// pace): the braking rollout then stops within v^2 / (2 * 8 m/s^2) <= 6 cm,
/// i.e. it holds the measured pose, and the vehicle is too slow to steer a
/// lateral offset away before it stops. The planner widens g_cnt only there.
inline constexpr double kNearStandstillMps = 1.0;

/// The braking rollout from the measured MPCC state `x0` with the k pinned inputs `pinned`
/// ({delta, a, s_dot} each) as a plan of the layout of `scene`'s maneuvers: every branch the
/// same rollout. It is also the reference of the plan verdict (planner/plan_verdict.h): what the
/// strongest braking a plan may command does to each safety row.
Plan braking_reference_plan(const Planner& planner, const std::vector<double>& x0,
                            const std::vector<double>& pinned, const OcpScene& scene);

/// The contouring errors {e_lon, e_lat} [m] of the braking rollout at the
/// state stages 0..N, from the measured MPCC state `x0` with the k pinned
/// inputs `pinned` ({delta, a, s_dot} each): OcpScene::reference_contouring.
std::vector<std::array<double, 2>> braking_reference_contouring(const Planner& planner,
                                                                const std::vector<double>& x0,
                                                                const std::vector<double>& pinned);

}  // namespace dtmpc
