#pragma once
// Edits of a run's scenario applied from the current instant: the closed loop continues from the
// ego's current state and time with the edited world (sim/closed_loop_run.h applies them at a
// replan boundary).
//
// An edit is an RFC 6902 JSON patch of the run's scenario document — scenario_to_json() of the
// scenario in force, the full document with every configuration key — so a run's edits replay
// exactly from its log: the document the run started from and each patch with the replan it
// preceded (io/run_log.h "edits"). The patched document is loaded by the strict loader with the
// built-in defaults (scenario_loader.h), as any scenario is.
//
// What an edit may change: agents (moved, added, removed; their existence probability, phantom
// resolution, size, behaviour), occluders, the goal, the duration and the whole configuration
// (sensor, prediction, decision, costs, limits, safety, horizon, model, backend, budget). What it
// may not: the routes, the ego and the intersections — the map and the ego's start, which the
// ego's current state is measured against — and the CommonRoad origin; changing those needs a
// restart from t = 0. How the agents continue is World's edited-world constructor (sim/world.h).
//
// What of the receding-horizon state stays valid (replan_continuity()):
//  - the warm start (the previous plan or iterate, shifted by k at the next replan: Planner) stays
//    unless the edit changes the shape or the dynamics of the OCP: t_s, N or k (horizon.*), the
//    planner's vehicle model, the vehicle parameters or the integration (integrator.*,
//    loop.dynamic_substeps) — the previous plan then has another layout or does not satisfy the
//    new dynamics. Without it the next solve is a cold start with the first solve's budget;
//  - the multipliers of the previous solve (Ipopt's dual warm start) stay with the warm start
//    unless the backend changes (they are the previous backend's);
//  - the pinned inputs — the inputs committed to the vehicle (planner/command_queue.h: the k that
//    execute during the next solve and the C segment after them) — stay unless t_s or k change:
//    each is a command for one t_s, and the next replan pins k of them. Otherwise the queue is
//    replaced by k steady inputs holding the current speed along the route, as before a run's
//    first replan.
// Anything else (costs, risk, sensor, prediction, decision, agents, occluders, budget) keeps all
// three: the previous plan is still a dynamically consistent initial guess of the changed
// problem (a guess that violates the new constraints noticeably starts Ipopt's multipliers cold
// anyway, as on every replan).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// What of the receding-horizon state survives an edit (see the file comment).
struct ReplanContinuity {
  bool warm_start_kept = true;   ///< the planner's warm start stays the next initial guess
  bool multipliers_kept = true;  ///< and its multipliers (implies warm_start_kept)
  bool pinned_inputs_kept = true;
  /// Why, in words: "kept: ..." or the changed keys, e.g. "horizon.num_steps 60 -> 40".
  std::string warm_start_reason;
  std::string pinned_inputs_reason;

  bool operator==(const ReplanContinuity&) const = default;
};

/// The continuity of an edit that changes the run configuration `before` into `after`.
ReplanContinuity replan_continuity(const RunConfig& before, const RunConfig& after);

/// An edit checked against the scenario in force, ready to be applied at a replan boundary.
struct PreparedEdit {
  nlohmann::json patch;     ///< RFC 6902 patch of the scenario document in force
  nlohmann::json document;  ///< that document after the patch (scenario_to_json(*scenario))
  std::shared_ptr<const Scenario> scenario;  ///< the edited scenario
  ReplanContinuity continuity;
  std::optional<int> undo_of;  ///< the index of the edit this one undoes (set by the caller)
};

/// Applies `patch` to `document` (scenario_to_json(current)) and loads the result with the strict
/// loader (built-in defaults). Throws ScenarioError (file `label`):
///  - a malformed patch or operation, or one that cannot apply (a path that does not exist, a
///    failed "test"): path "/patch/<i>/<member>" (e.g. "/patch/2/path"), the reason names the
///    document pointer and why;
///  - a loader error of the patched document: the operation that wrote the offending value
///    (patch_pointer_of); the reason starts with the loader's pointer
///    ("/agents/0/existence_probability: must be in [0, 1], got 1.5");
///  - a change the current instant cannot take (check_mid_run_edit), mapped the same way.
/// The edited scenario keeps `current`'s source and CommonRoad origin.
PreparedEdit prepare_edit(const Scenario& current, const nlohmann::json& document,
                          const nlohmann::json& patch, const std::string& label = "edit");

/// The edit that turns `current` (whose document is `document`) into `edited`, a scenario loaded
/// otherwise (e.g. a whole edited document): the patch is the RFC 6902 difference of the two
/// scenario documents, applied with prepare_edit(), so the scenario built is exactly the one a
/// replay builds. Throws ScenarioError as check_mid_run_edit() does (document pointers).
PreparedEdit prepare_edit_to(const Scenario& current, const nlohmann::json& document,
                             const Scenario& edited, const std::string& label = "edit");

/// The member of `patch` that wrote the document's `pointer`: the last operation whose path is
/// the pointer, encloses it or lies inside it — "/patch/<i>/value" when it has a value,
/// "/patch/<i>" otherwise (remove, move, copy); "/patch" when none does.
std::string patch_pointer_of(const nlohmann::json& patch, const std::string& pointer);

/// Throws ScenarioError (file `label`, path the first offending member: "/routes", "/ego",
/// "/ego/s_m", "/intersections", "/commonroad") when `after` changes what an edit from the
/// current instant may not change (see the file comment).
void check_mid_run_edit(const Scenario& before, const Scenario& after, const std::string& label);

}  // namespace dtmpc
