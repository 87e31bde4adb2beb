#pragma once
// The JSON log of a closed-loop run (`dtmpc run --out FILE.json`), schema
// "dtmpc.run/2". The same per-replan record is the data of the dashboard's
// SSE `replan` event (docs/dashboard.md, "Event schema"), so what the page
// draws is what the file holds.
//
// Every replan record is serialized from the PlannerStep and its ReplanRecord
// (planner/replan_record.h: verdict, sigmas, ellipses and collision distances
// computed once); the JSON Schema of the file is docs/schema/run_log.schema.json.
//
// Top level:
//   "schema"   "dtmpc.run/2"
//   "scenario", "planner", "model", "solver", "config" (the full run configuration),
//   "world"    static geometry and constants (world_to_json),
//   "document" the scenario document the run started from (scenario_to_json), which a replay
//              loads (sim/replay.h),
//   "edits"    the edits applied from the current instant, one per line (edit_to_json),
//   "steps"    one record per replan (step_to_json), one line each in the file,
//   "trajectory"  the executed motion per tick (t_s),
//   "summary"  the RunSummary metrics (see sim/closed_loop.h),
//   "stopped_early"  true when the run was ended before its duration.
//
// A replan record keeps every field of schema 1 — "t_s", "accepted", "note",
// "ego_measured", "pinned_inputs", "plan" (branches: maneuver, weight, states,
// inputs; they share support points 0..shared_until_index), "z_plan",
// "weights", "decision", "chance_margins", "collision_distance",
// "max_violation_by_family", "min_chance_margin_m", "z_plan_margin_m",
// "min_clearance_m", "visible_until_s_m", "yield_stop_s_m", "solver" — and
// adds "index" (0-based replan number), "t_pin_s" (the solve's wall-clock
// budget), "verdict" (the shared evaluator's judgement), "perception" (the
// planner's input), "truth" (the simulator's state at the replan),
// "predictions" (per object, columns over the support points: pose,
// ego-route s/d, sigmas, occupancy-ellipse semi-axes) and "ticks" (the
// ticks executed until the next replan, rows as in "trajectory").
//
// Numbers: every double is written with at most kLogSignificantDigits
// significant digits, the predictions with kPredictionSignificantDigits (the
// shortest decimal that reads back as the rounded value), so a record has
// the same text in a file and on the wire and an M = 2, N = 60 record stays
// below 32 KiB (30 KB with four predicted objects). Non-finite numbers are
// null.

#include <string>

#include <nlohmann/json.hpp>

#include "dtmpc/planner/replan_record.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

inline constexpr const char* kRunLogSchema = "dtmpc.run/2";
/// Significant digits of every logged double: 6 digits resolve 1 cm at 10 km
/// and 1 us at 1 s, far below the simulator's noise.
inline constexpr int kLogSignificantDigits = 6;

/// Significant digits of the predicted objects' columns (see step_to_json).
inline constexpr int kPredictionSignificantDigits = 5;

/// `value` rounded to `digits` significant digits, as the JSON number the
/// log writes (null when not finite).
nlohmann::json log_number(double value, int digits = kLogSignificantDigits);

nlohmann::json summary_to_json(const RunSummary& summary);
/// The record's "verdict" (ReplanRecord::verdict, judge_replan): "ok" when
/// the plan was accepted and its largest constraint violation is within the
/// tolerance, "label" saying it in words, "total_cost", "cost_by_family"
/// (weighted, by CostFamily name), "max_violation", "tolerance",
/// "within_tolerance", "min_collision_distance".
nlohmann::json verdict_to_json(const ReplanVerdict& verdict);
/// The PlannerStep's own part of a replan record (the schema-1 fields but
/// collision_distance, which the ReplanRecord holds).
nlohmann::json step_to_json(const PlannerStep& step, int state_dim);
/// What a planner alone knows of a replan (the part a `dtmpc node` publishes
/// as dtmpc_msgs/Plan): the step's part plus the record's index, verdict,
/// collision_distance and predictions (the scene's objects with the record's
/// sigmas and ellipses), and t_pin_s. `config` gives the state layout. Throws
/// std::logic_error when `record` does not have one prediction per object
/// and one entry per sample (it was not made from `step`).
nlohmann::json plan_record_to_json(const PlannerStep& step, const ReplanRecord& record,
                                   const RunConfig& config);
/// The record's "perception" block: what `step` was planned on (the ego's s
/// is the last entry of step.x0).
nlohmann::json perception_record_to_json(const Perception& perception, const PlannerStep& step);
/// The full record of replan `index` of `run` (its step and record): plan_record_to_json plus
/// "perception", and the simulator's "truth" and "ticks".
nlohmann::json step_to_json(const RunResult& run, int index);
/// The run's static world: routes with their centerline polylines,
/// occluders, intersections, agent specs, the ego's body and collision
/// circles, and the horizon and safety constants (config as in `run`).
nlohmann::json world_to_json(const Scenario& scenario, const RunConfig& config);
/// The keep/invalidate decision of an edit (sim/scenario_edit.h) as two members:
/// "warm_start" {kept, multipliers_kept, reason} and "pinned_inputs" {kept, reason}.
nlohmann::json continuity_to_json(const ReplanContinuity& continuity);
/// One applied edit, as the log's "edits" entries and the SSE `edit` event write it: "index",
/// "before_replan" (the replan it preceded), "t_s", "patch" (RFC 6902, of the scenario document
/// before it), "undo_of" (the edit it undoes, or null), "warm_start", "pinned_inputs"
/// (continuity_to_json), and the "world" (world_to_json) and "config" in force from then on.
nlohmann::json edit_to_json(const AppliedEdit& edit);
/// The whole log as one JSON value (parse(run_log_text(...)) equals it).
nlohmann::json run_to_json(const Scenario& scenario, const RunResult& run);
/// The file text of the log: the keys above in that order, one step record
/// and one trajectory row per line, newline-terminated.
std::string run_log_text(const Scenario& scenario, const RunResult& run);

/// The first difference between two replan records apart from their timing members — which
/// measure the machine, not the plan: solver.solve_ms, setup_ms, replan_ms, derivative_ms,
/// function_ms, linear_solver_ms, and an SSE event's emitted_unix_ms — as "<JSON pointer>: <a>
/// vs <b>" (a member only one has: "<pointer>: missing in a" or "... in b"); "" when identical.
std::string replan_record_difference(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace dtmpc
