#pragma once
// How far apart two plans of the same replan are: the distance the backend
// race reports between each backend's plan and the reference backend's.

#include <limits>

#include "dtmpc/ocp/trajectory.h"

namespace dtmpc {

/// The largest distance [m] between the planned positions of two plans:
///   d(A, B) = max over the maneuvers m that both plans have (matched by
///             name) and the support points i = 0..min(N_A, N_B) of
///             || (x, y)_A,m(i) - (x, y)_B,m(i) ||_2,
/// the positions being the first two state entries (x, y of every planner
/// model's state layout). Both plans must start at the same instant (the same
/// replan), so support point i is the same time in both. 0 for identical
/// plans; NaN when they share no maneuver, a plan has no branch (nothing to
/// compare is no distance of 0) or a compared position is NaN.
double plan_position_distance_m(const Plan& a, const Plan& b);

}  // namespace dtmpc
