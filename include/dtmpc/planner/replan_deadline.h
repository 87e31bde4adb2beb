#pragma once
// The real-time deadline of a replan (paper Section V-A): the solve runs while the k pinned inputs
// execute, so a plan whose setup and solve took longer than its wall-clock budget t_pin arrives
// too late to be executed (in the wall-clock budget mode). Applied by every loop that executes
// plans (sim/closed_loop.h and `dtmpc node`), so they judge lateness alike.

#include "dtmpc/planner/planner.h"

namespace dtmpc {

/// Marks an accepted step whose setup and solve ran over step->time_budget_s as not accepted
/// (note "over the time budget", deadline_missed). In the iterations budget mode
/// (config.solver.deterministic()) the solver's iteration budget is the deadline and no clock may
/// change the outcome: nothing is marked. Returns whether the step was marked.
inline bool enforce_replan_deadline(const RunConfig& config, PlannerStep* step) {
  if (step->solved && !config.solver.deterministic() &&
      step->summary.wall_time_s + step->setup_ms * 1e-3 > step->time_budget_s) {
    step->solved = false;
    step->deadline_missed = true;
    step->note = "over the time budget";
    return true;
  }
  return false;
}

}  // namespace dtmpc
