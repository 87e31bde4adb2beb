#pragma once
// Fault injection for the closed loop (LoopHooks, sim/loop_hooks.h): what a
// sensor or a solver can throw at the planner. Each fault fires at the
// replans first, first + every, first + 2 every, ... (replan index from 0).
// The loop must turn every one into a logged fallback and go on
// (tests/sim/fault_injection_test.cc): the previous plan's re-checked
// continuation where the perception is usable, else the Z-plan.

#include <string>
#include <string_view>
#include <vector>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/loop_hooks.h"

namespace dtmpc {

enum class Fault {
  kNanMeasurement,        ///< the measured ego speed is NaN
  kInfMeasurement,        ///< an object's position is +Inf
  kObjectInsideEgo,       ///< a (valid) object appears at the ego's measured position
  kIndefiniteCovariance,  ///< an object's position covariance is not positive semi-definite
  kDroppedFrame,          ///< the perception frame never arrives
  kBudgetExhausted,       ///< the solve gets no time (time budget 0: kTimeLimit)
  kBackendThrows,         ///< the backend throws from solve()
  kBackendGarbage,        ///< the backend reports success at a point of NaNs
  kBackendWildPoint,      ///< the backend reports success at a finite point far from feasible
};

std::string_view to_string(Fault fault);
/// Throws std::invalid_argument listing the names for an unknown one.
Fault parse_fault(std::string_view name);
std::vector<Fault> all_faults();

struct FaultInjection {
  Fault fault = Fault::kDroppedFrame;
  int first = 0;  ///< first replan index it fires at
  int every = 1;  ///< period in replans (>= 1)
};

/// Hooks that inject `faults` into runs of `scenario` (kept by reference: it
/// must outlive the hooks). Injected objects are cars on the ego route;
/// perception faults on a frame without objects (kInfMeasurement,
/// kIndefiniteCovariance) add one 30 m ahead first.
LoopHooks fault_hooks(const Scenario& scenario, const std::vector<FaultInjection>& faults);

}  // namespace dtmpc
