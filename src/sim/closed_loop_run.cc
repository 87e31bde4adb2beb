#include "dtmpc/sim/closed_loop_run.h"

#include <string>
#include <utility>

#include "dtmpc/planner/replan_deadline.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc {
namespace {

/// A replan that was not attempted or whose planner call threw: logged like a
/// rejected solve, so the loop falls back and the log says why.
PlannerStep failed_step(const LoopSimulation::Request& r, SolveStatus status,
                        const std::string& why) {
  PlannerStep step;
  step.time_s = r.time_s;
  step.x0 = r.x0;
  step.pinned = r.pinned;
  step.summary.status = status;
  step.summary.message = why;
  step.note = why;
  return step;
}

std::unique_ptr<Planner> make_planner(const Scenario& scenario, const LoopHooks& hooks) {
  std::unique_ptr<Solver> solver =
      make_solver(scenario.config.loop.solver, backend_options(scenario.config));
  if (hooks.solver_decorator) solver = hooks.solver_decorator(std::move(solver));
  return std::make_unique<Planner>(scenario, std::move(solver));
}

}  // namespace

ClosedLoopRun::ClosedLoopRun(std::shared_ptr<const Scenario> scenario, LoopHooks hooks)
    : scenario_(std::move(scenario)), hooks_(std::move(hooks)) {
  planner_ = make_planner(*scenario_, hooks_);
  sim_ = std::make_unique<LoopSimulation>(*scenario_, *planner_, hooks_);
}

ClosedLoopRun::~ClosedLoopRun() = default;

bool ClosedLoopRun::done() const { return sim_->done(); }
double ClosedLoopRun::time_s() const { return sim_->time_s(); }
int ClosedLoopRun::replans() const { return static_cast<int>(sim_->run().steps.size()); }
const RunResult& ClosedLoopRun::run() const { return sim_->run(); }
RunResult ClosedLoopRun::result() { return sim_->result(); }

const nlohmann::json& ClosedLoopRun::document() {
  if (document_.is_null()) document_ = scenario_to_json(*scenario_);
  return document_;
}

const PlannerStep& ClosedLoopRun::replan() {
  const LoopSimulation::Request& r = sim_->begin_replan();
  PlannerStep step;
  if (!r.fault.empty()) {
    step = failed_step(r, SolveStatus::kNotRun, r.fault);
  } else {
    try {
      step = planner_->replan(r.time_s, r.x0, r.pinned, r.perception);
    } catch (const std::exception& e) {
      step =
          failed_step(r, SolveStatus::kNumericalError, std::string("planner threw: ") + e.what());
    }
  }
  enforce_replan_deadline(scenario_->config, &step);
  sim_->finish_replan(std::move(step));
  return sim_->run().steps.back();
}

const AppliedEdit& ClosedLoopRun::apply(PreparedEdit edit) {
  check_mid_run_edit(*scenario_, *edit.scenario, "edit");
  if (initial_document_.is_null()) initial_document_ = document();
  // The continuity from the configuration in force (the edit may have been prepared before an
  // earlier one was applied: against the same scenario, then).
  const ReplanContinuity continuity = replan_continuity(scenario_->config, edit.scenario->config);
  std::unique_ptr<Planner> planner = make_planner(*edit.scenario, hooks_);
  const std::vector<std::string> moved =
      sim_->rebind(*edit.scenario, *planner, continuity.pinned_inputs_kept);
  planner->adopt_memory(planner_->release_memory(), continuity.warm_start_kept,
                        continuity.multipliers_kept, moved);
  planner_ = std::move(planner);
  AppliedEdit record;
  record.index = static_cast<int>(sim_->run().edits.size());
  record.before_replan = replans();
  record.time_s = time_s();
  record.patch = std::move(edit.patch);
  record.undo_of = edit.undo_of;
  record.continuity = continuity;
  record.scenario = edit.scenario;
  sim_->record_edit(std::move(record), initial_document_);
  scenario_ = std::move(edit.scenario);
  document_ = std::move(edit.document);
  return sim_->run().edits.back();
}

RunResult run_closed_loop(const Scenario& scenario, const ProgressCallback& progress,
                          const ReplanCallback& on_replan, const LoopHooks& hooks) {
  // A non-owning pointer: the caller keeps `scenario` alive for the whole call.
  ClosedLoopRun loop(std::shared_ptr<const Scenario>(std::shared_ptr<void>(), &scenario), hooks);
  while (!loop.done()) {
    loop.replan();
    if (progress) progress(loop.time_s(), scenario.config.loop.duration_s);
    if (on_replan && !on_replan(loop.run(), loop.replans() - 1)) {
      const bool early = !loop.done();
      RunResult run = loop.result();
      run.stopped_early = early;
      return run;
    }
  }
  return loop.result();
}

}  // namespace dtmpc
