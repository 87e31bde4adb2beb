#pragma once
// The closed loop (paper Section V-A): every k steps the planner replans from
// a noisy measurement while the k pinned inputs execute; the C segment of a
// committed plan becomes the next pinned segment. When a replan fails or runs
// over its time budget, the planner re-checks its previous plan's
// continuation against the current perception and commits it when it is
// still safe (PlannerStep::continued); otherwise the vehicle keeps executing
// what was committed (support points up to 2k), then that plan's Z-plan: full
// braking. Never a crash; every such step is logged and counted.
//
// Faults never abort a run: a dropped perception frame, a perception that
// fails Perception::IsValid (NaN or Inf, a covariance that is not positive
// semi-definite, ...), an object reported overlapping the ego's measured
// footprint and a planner that throws end as a failed replan whose
// PlannerStep::note says why, and the vehicle falls back as above. Without a
// usable measurement the planner's state is the last measured one rolled
// forward over the inputs executed since (dead reckoning with the planner's
// model). Fault injection plugs in through LoopHooks (sim/loop_hooks.h).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtmpc/environment/perception.h"
#include "dtmpc/planner/command_queue.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/planner/replan_record.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/goal.h"
#include "dtmpc/sim/loop_hooks.h"
#include "dtmpc/sim/scenario_edit.h"

namespace dtmpc {

/// One simulator tick (t_s) of the executed motion.
struct Tick {
  double time_s = 0.0;
  std::vector<double> ego;  ///< true state [x, y, psi, v, (v_y, r)]
  double s_m = 0.0;         ///< projected on the ego route
  double delta_rad = 0.0;   ///< executed steering
  double accel_mps2 = 0.0;  ///< executed longitudinal acceleration command
  /// Input from the fallback: the Z-plan (full braking) after a failed or late
  /// replan left nothing validated to execute (neither an accepted plan nor the
  /// previous plan's continuation).
  bool fallback = false;
  bool z_plan = false;     ///< same as fallback (kept for log readers)
  bool collision = false;  ///< ego overlaps a real agent
  double min_gap_m = 0.0;  ///< true distance to the nearest real agent
};

struct RunSummary {
  int collisions = 0;  ///< collision events (contacts starting) with real agents
  double min_clearance_m = 0.0;
  double min_true_gap_m = 0.0;
  double min_chance_margin_m = 0.0;
  double min_z_plan_margin_m = 0.0;
  double max_decel_mps2 = 0.0;
  double max_abs_jerk_mps3 = 0.0;
  double rms_jerk_mps3 = 0.0;
  double min_speed_mps = 0.0;
  double final_speed_mps = 0.0;
  double distance_travelled_m = 0.0;
  /// Over the replans whose solver ran (SolveSummary::ran(); a fault that skips the solver is
  /// no 0 ms solve); 0 when none did.
  double solve_ms_median = 0.0, solve_ms_p95 = 0.0, solve_ms_max = 0.0;
  double iterations_median = 0.0;
  int replans = 0;
  /// Replans rejected for another reason than the budget (status
  /// infeasible, numerical_error, max_iterations, ..., or a plan the
  /// evaluator refused); deadline misses are not among them.
  int solver_failures = 0;
  /// Replans whose budget ran out (PlannerStep::deadline_missed):
  /// time_limit_replans + late_replans.
  int deadline_misses = 0;
  int time_limit_replans = 0;  ///< the solver stopped at its budget (status time_limit)
  int late_replans = 0;        ///< solved, but after the wall-clock deadline (not executed)
  int infeasible_replans = 0;  ///< status infeasible (part of solver_failures)
  /// Replans whose solve gave no acceptable plan (a deadline miss or a solver failure) and whose
  /// previous plan continued instead (PlannerStep::continued): its ticks are not the fallback.
  int continued_replans = 0;
  int fallback_steps = 0;  ///< ticks executed from the fallback (Z-plan)
  int z_plan_steps = 0;    ///< the same count (kept for log readers)
  /// Scenarios with a goal region (Scenario::goal): whether the ego reached
  /// it, judged on the initial state and every tick (sim/goal.h), and how or
  /// why not. Unset without a goal.
  std::optional<bool> goal_reached;
  std::string goal_note;
  /// CommonRoad scenarios (Scenario::commonroad): no overlap of the ego's
  /// rectangle with a recorded obstacle at any time step, judged as
  /// CommonRoad would (commonroad/run_judge.h judge_commonroad(), which the
  /// reporters of a run call: the closed loop leaves these unset). Unset when
  /// not a CommonRoad scenario (note empty) or when it cannot be judged (the
  /// note says why).
  std::optional<bool> commonroad_collision_free;
  std::string commonroad_collision_note;
};

/// Ground truth of one agent at a replan (what the perception may or may not
/// report): its pose, speed and whether it exists at all.
struct AgentSnapshot {
  std::string id;
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
  double speed_mps = 0.0;  ///< along its route
  double s_m = 0.0;        ///< along its route
  bool real = true;        ///< false: a phantom detection (nothing is there)
};

/// What surrounded replan i of a run besides the planner's own output: the
/// perception it was given, the truth at that instant, and the ticks executed
/// from this replan to the next.
struct ReplanContext {
  Perception perception;              ///< the planner's input (noisy, possibly phantoms)
  std::vector<double> ego;            ///< true ego state, layout as Tick::ego
  double ego_s_m = 0.0;               ///< true ego position along the ego route
  std::vector<AgentSnapshot> agents;  ///< every scripted agent, real or phantom
  int first_tick = 0;                 ///< index into RunResult::ticks
  int num_ticks = 0;                  ///< ticks executed after this replan (k, fewer at the end)
};

/// An edit applied from the current instant (sim/scenario_edit.h), as the run records it.
struct AppliedEdit {
  int index = 0;               ///< 0-based number of the edit in its run
  int before_replan = 0;       ///< applied at the boundary before replan `before_replan`
  double time_s = 0.0;         ///< simulated time of that boundary [s]
  nlohmann::json patch;        ///< RFC 6902 patch of the scenario document in force before it
  std::optional<int> undo_of;  ///< the edit it undoes, if it is an undo
  ReplanContinuity continuity;
  std::shared_ptr<const Scenario> scenario;  ///< the scenario in force from then on
};

struct RunResult {
  std::string scenario;
  RunConfig config;                 ///< the configuration the run started with (see config_at)
  std::vector<double> initial_ego;  ///< true ego state at t = 0 (layout of Tick::ego)
  std::vector<PlannerStep> steps;
  /// One per step, same index: what the serialized replan record derives from the step (verdict,
  /// sigmas, ellipses; planner/replan_record.h), made once when the step was committed.
  std::vector<ReplanRecord> records;
  std::vector<ReplanContext> contexts;  ///< one per step, same index
  std::vector<Tick> ticks;
  RunSummary summary;
  /// The run ended before config.loop.duration_s because a ReplanCallback
  /// returned false.
  bool stopped_early = false;
  /// The scenario document the run started from (scenario_to_json), which the first edit
  /// patches; null for a run without edits (a log then writes its scenario's document).
  nlohmann::json document;
  /// The edits applied from the current instant, in order.
  std::vector<AppliedEdit> edits;
  /// The configuration replan `index` (or the ticks it commanded) ran with: config, or that of
  /// the last edit applied before it.
  const RunConfig& config_at(int index) const;
};

/// The simulated side of the closed loop, shared by the in-process loop (run_closed_loop) and the
/// simulator across processes (`dtmpc sim --dds`, the planner in `dtmpc node`): the scripted
/// world, the sensor, the true ego and the inputs committed to it (CommandQueue). Each replan is
/// begin_replan() (sense, measure the MPCC state, pin k inputs), then whatever plans, then
/// finish_replan(step) (commit the step, execute k ticks with their collision checks). Whether the
/// step came from a Planner in this process or from a DDS message, the ticks are the same code.
class LoopSimulation {
 public:
  /// What the planner is asked at one replan.
  struct Request {
    double time_s = 0.0;
    Perception perception;
    std::vector<double> x0;      ///< measured MPCC state (Planner::mpcc_state)
    std::vector<double> pinned;  ///< k * {delta, a, s_dot} executing during the solve
    /// Non-empty when no plan may be made from this request (a dropped or invalid perception
    /// frame, an object reported inside the ego): the reason, for the failed replan's note.
    /// x0 is then the last usable measurement rolled forward over the inputs executed since.
    std::string fault;
  };

  /// Keeps references to `scenario` and `helpers` (a planner of the scenario, used only for its
  /// route-following helpers: hold, prediction and Z-plan inputs), which must outlive it.
  /// `hooks.perception_filter` sees every perception before the request is formed.
  LoopSimulation(const Scenario& scenario, const Planner& helpers, LoopHooks hooks = {});
  ~LoopSimulation();
  LoopSimulation(const LoopSimulation&) = delete;
  LoopSimulation& operator=(const LoopSimulation&) = delete;

  /// The run's duration (loop.duration_s) has been simulated or the ego reached the goal region.
  bool done() const { return tick_ >= total_ticks_ || goal_reached_; }
  double time_s() const;
  /// Senses the world at the current tick and forms the replan request.
  const Request& begin_replan();
  /// Commits `step` (accepted: its C segment follows the pinned inputs; otherwise the committed
  /// inputs run out into the Z-plan) and executes up to k ticks. Records the step, its record
  /// (`record`, e.g. as a Plan message carried it, or else make_replan_record(step) with the
  /// scenario's configuration and the replan's index) and the ticks.
  void finish_replan(PlannerStep step, std::optional<ReplanRecord> record = std::nullopt);
  /// The run so far (steps and ticks; the summary is filled by result()).
  const RunResult& run() const { return run_; }
  /// The finished run with its summary.
  RunResult result();

  /// Continues with `scenario`, an edit of the current one, and `helpers`, a planner of it (both
  /// must outlive the simulation or the next rebind), between replans (sim/scenario_edit.h): the
  /// world and the sensor continue (World's and Sensor's edited-world constructors), the ego
  /// keeps its true state (converted when the simulated model changes: to the dynamic bicycle
  /// without side slip at the yaw rate of the route's curvature, from it by dropping v_y and r),
  /// time goes on, the run's end follows the new duration. The committed inputs stay when
  /// `keep_pinned_inputs` (same t_s and k), else k steady inputs hold the current speed along the
  /// route. Returns the ids of the agents the edit placed, moved or restarted.
  std::vector<std::string> rebind(const Scenario& scenario, const Planner& helpers,
                                  bool keep_pinned_inputs);
  /// Records an applied edit in the run (RunResult::edits); `initial_document` is the document
  /// the run started from, kept with the first edit (RunResult::document).
  void record_edit(AppliedEdit edit, const nlohmann::json& initial_document);

 private:
  const Scenario* scenario_;
  const Planner* planner_;
  LoopHooks hooks_;
  struct State;
  std::unique_ptr<State> state_;
  RunResult run_;
  Request request_;
  int tick_ = 0;
  int total_ticks_ = 0;
  /// Time is time_base_s_ + (tick_ - tick_base_) t_s: an edit that changes t_s starts a new base.
  double time_base_s_ = 0.0;
  int tick_base_ = 0;
  bool goal_reached_ = false;
  bool reaches_goal(double t_s, const std::vector<double>& ego) const;
};

/// The true initial ego state of `scenario` in the layout of `sim_model`
/// (sim/sensor.h EgoTruth): on the ego route at (s_m, d_m) with the ego's
/// heading_rad (default: the route's heading) and the ego speed; the dynamic bicycle starts without
/// side slip at the yaw rate of the route's curvature.
std::vector<double> initial_ego_state(const Scenario& scenario, VehicleModelKind sim_model);

/// progress(t_s, duration_s) is called after every replan (may be empty).
using ProgressCallback = std::function<void(double, double)>;

/// on_replan(run, i) is called on the run's thread after replan i and the
/// ticks it commanded have executed: run.steps[i], run.contexts[i] and the
/// ticks up to run.contexts[i].first_tick + num_ticks are final (the summary
/// is not yet computed). Returning false ends the run there (the result is
/// summarised over what ran and flagged stopped_early). The callback may
/// block, e.g. while a user has paused the run: simulated time does not
/// advance meanwhile.
using ReplanCallback = std::function<bool(const RunResult&, int)>;

/// Runs `scenario` in closed loop with its configuration. In the wall-clock
/// budget mode a replan whose setup and solve exceed its time budget is not
/// executed and counts as a deadline miss; in the iterations mode the
/// solver's iteration budget is the deadline and the run reads no clock that
/// could change its outcome. The run lasts loop.duration_s, or ends at the
/// first tick that reaches the scenario's goal region.
RunResult run_closed_loop(const Scenario& scenario, const ProgressCallback& progress = {},
                          const ReplanCallback& on_replan = {}, const LoopHooks& hooks = {});

/// Summary metrics of a run (RunResult::summary), from its ticks and steps
/// (without the goal and CommonRoad verdicts, which need the scenario:
/// judge_goal_of() and commonroad/run_judge.h judge_commonroad()).
RunSummary summarize(const RunResult& run);

/// The executed ego motion of `run`: its initial state and every tick.
std::vector<EgoSample> ego_samples(const RunResult& run);

/// Fills the goal verdict of run->summary (goal_reached, goal_note) when the
/// scenario has a goal region (sim/goal.h judge_goal() over ego_samples());
/// run_closed_loop() and LoopSimulation::result() call it.
void judge_goal_of(const Scenario& scenario, RunResult* run);

}  // namespace dtmpc
