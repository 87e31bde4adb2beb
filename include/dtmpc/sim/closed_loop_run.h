#pragma once
// A closed-loop run driven replan by replan, which accepts edits of its scenario at replan
// boundaries: the loop continues from the current ego state and time with the edited world
// (sim/scenario_edit.h). run_closed_loop() is this class driven to the end without edits; the
// dashboard's runs (server/run_manager.h) apply the edits a user makes, and a run log's edits
// replay through it (sim/replay.h).
//
// At an edit the run rebuilds what depends on the scenario — the world and the sensor
// (LoopSimulation::rebind), the solver and the planner (its memory handed over:
// Planner::adopt_memory) — and keeps the ego's true state, the time, the committed inputs and
// the planner's warm start as far as replan_continuity() says they remain valid. Each applied
// edit is recorded in the run (RunResult::edits) with the replan it precedes.

#include <memory>

#include <nlohmann/json.hpp>

#include "dtmpc/planner/planner.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/scenario_edit.h"

namespace dtmpc {

class ClosedLoopRun {
 public:
  /// The run of `scenario` (shared: the caller may keep it) as run_closed_loop() makes it: the
  /// configured backend (wrapped by hooks.solver_decorator), the planner, the simulation.
  explicit ClosedLoopRun(std::shared_ptr<const Scenario> scenario, LoopHooks hooks = {});
  ~ClosedLoopRun();
  ClosedLoopRun(const ClosedLoopRun&) = delete;
  ClosedLoopRun& operator=(const ClosedLoopRun&) = delete;

  /// The duration has been simulated or the goal region reached.
  bool done() const;
  double time_s() const;
  int replans() const;
  /// The scenario in force (the last edit's, or the one the run started with).
  const Scenario& scenario() const { return *scenario_; }
  const std::shared_ptr<const Scenario>& scenario_ptr() const { return scenario_; }
  /// The planner in force (rebuilt at every edit).
  const Planner& planner() const { return *planner_; }
  /// Its document (scenario_to_json), which the next edit patches.
  const nlohmann::json& document();

  /// One replan and the ticks it commands: sense, plan (a fault or a throwing planner is a
  /// failed step, never an exception), the deadline, commit, execute. Precondition: !done().
  const PlannerStep& replan();

  /// Applies `edit`, prepared against scenario() and document() (prepare_edit), from the current
  /// instant, before the next replan; returns its record (RunResult::edits). Throws ScenarioError
  /// if the edit changes what check_mid_run_edit() refuses (an edit prepared against another
  /// scenario); nothing is changed then.
  const AppliedEdit& apply(PreparedEdit edit);

  /// The run so far.
  const RunResult& run() const;
  /// The run with its summary (steps, ticks, edits).
  RunResult result();

 private:
  std::shared_ptr<const Scenario> scenario_;
  LoopHooks hooks_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<LoopSimulation> sim_;
  nlohmann::json document_;          ///< of scenario_, computed when first needed
  nlohmann::json initial_document_;  ///< of the scenario the run started with
};

}  // namespace dtmpc
