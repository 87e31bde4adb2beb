#pragma once
// The closed loop (paper Section V-A): every k steps the planner replans from
// a noisy measurement while the k pinned inputs execute; the C segment of an
// accepted plan becomes the next pinned segment. When a replan fails or runs
// over its time budget, the vehicle keeps executing its previous plan as far
// as that plan was covered by the safety constraints (its support points up
// to 2k), then that plan's Z-plan: full braking. Never a crash; every such
// step is logged and counted.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dtmpc/planner/planner.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// One simulator tick (t_s) of the executed motion.
struct Tick {
  double time_s = 0.0;
  std::vector<double> ego;  ///< true state [x, y, psi, v, (v_y, r)]
  double s_m = 0.0;         ///< projected on the ego route
  double delta_rad = 0.0;   ///< executed steering
  double accel_mps2 = 0.0;  ///< executed longitudinal acceleration command
  /// Input from the fallback: the Z-plan (full braking) after a failed or late
  /// replan left nothing validated to execute.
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
  int fallback_steps = 0;      ///< ticks executed from the fallback (Z-plan)
  int z_plan_steps = 0;        ///< the same count (kept for log readers)
  /// Scenarios with a goal region (Scenario::goal): whether the ego reached
  /// it, judged on the initial state and every tick (sim/goal.h), and how or
  /// why not. Unset without a goal.
  std::optional<bool> goal_reached;
  std::string goal_note;
  /// CommonRoad scenarios (Scenario::commonroad): no overlap of the ego's
  /// rectangle with a recorded obstacle at any time step, judged as
  /// CommonRoad would (sim/commonroad_judge.h). Unset when not a CommonRoad
  /// scenario (note empty) or when it cannot be judged (the note says why).
  std::optional<bool> commonroad_collision_free;
  std::string commonroad_collision_note;
};

struct RunResult {
  std::string scenario;
  RunConfig config;
  std::vector<double> initial_ego;  ///< true ego state at t = 0 (layout of Tick::ego)
  std::vector<PlannerStep> steps;
  std::vector<Tick> ticks;
  RunSummary summary;
};

/// The true initial ego state of `scenario` in the layout of `sim_model`
/// (sim/sensor.h EgoTruth): on the ego route at (s_m, d_m) with the ego's
/// heading_rad (default: the route's heading) and the ego speed; the dynamic bicycle starts without
/// side slip at the yaw rate of the route's curvature.
std::vector<double> initial_ego_state(const Scenario& scenario, VehicleModelKind sim_model);

/// progress(t_s, duration_s) is called after every replan (may be empty).
using ProgressCallback = std::function<void(double, double)>;

/// Runs `scenario` in closed loop with its configuration. In the wall-clock
/// budget mode a replan whose setup and solve exceed its time budget is not
/// executed and counts as a deadline miss; in the iterations mode the
/// solver's iteration budget is the deadline and the run reads no clock that
/// could change its outcome. The run
/// lasts loop.duration_s, or ends at the first tick that reaches the
/// scenario's goal region.
RunResult run_closed_loop(const Scenario& scenario, const ProgressCallback& progress = {});

/// Summary metrics of a run (RunResult::summary), from its ticks and steps
/// (without the goal and CommonRoad verdicts, which need the scenario:
/// judge_benchmark() in sim/commonroad_judge.h).
RunSummary summarize(const RunResult& run);

}  // namespace dtmpc
