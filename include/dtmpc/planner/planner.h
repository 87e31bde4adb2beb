#pragma once
// The receding-horizon decision-theoretic planner (paper Section V-A, V-F):
// each replan builds the scene (predictions, F_DT branches and weights,
// safety indicators), warm-starts from the previous plan shifted by k steps,
// solves the OCP and judges the result with the shared evaluator.
//
// The planner never throws for solver failures: a failed or late solve, or a
// plan the verdict rejects (planner/plan_verdict.h), is reported in
// PlannerStep (solved = false). The planner then re-checks the continuation
// of the last committed plan against this replan's perception with the same
// verdict; when it passes it is committed instead (continued = true), the
// paper's Z-plan being the last resort, not the first. Otherwise the caller
// executes what was committed, then its Z-plan (sim/closed_loop.h).
//
// Sources, one step each: src/planner/planning_scene.cc (the scene),
// warm_start.cc (the initial guess), z_plan.cc (the Z-plan), planner.cc
// (replan, which runs them and the solve); object tracking is ObjectTracker
// (planner/object_tracking.h).

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtmpc/environment/perception.h"
#include "dtmpc/ocp/evaluator.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/ocp/transcription.h"
#include "dtmpc/planner/decision.h"
#include "dtmpc/planner/goal_speed.h"
#include "dtmpc/planner/object_tracking.h"
#include "dtmpc/planner/z_plan.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/solvers/solver.h"

namespace dtmpc {

struct PlannerStep {
  double time_s = 0.0;
  /// The solve returned a usable plan and the verdict (planner/plan_verdict.h) accepted it.
  bool solved = false;
  /// The solve gave no acceptable plan, and `plan` is the continuation of the last committed plan
  /// (its inputs shifted by the steps executed since, rolled out from this replan's measured
  /// state and pinned inputs), which passed the same verdict against this replan's perception:
  /// it is committed as an accepted plan would be. Never set together with `solved`.
  bool continued = false;
  /// Whether `plan` is committed (its inputs k..2k-1 follow the pinned ones).
  bool committed() const { return solved || continued; }
  std::string note;  ///< why the solve's plan was rejected, if it was (and what continued)
  Plan plan;         ///< the committed plan, or the rejected candidate
  ZPlan z_plan;
  SolveSummary summary;
  OcpEvaluation evaluation;
  DecisionResult decision;
  OcpScene scene;
  std::vector<double> x0;        ///< measured MPCC state the plan starts from
  std::vector<double> pinned;    ///< the k inputs executed during the solve
  double min_clearance_m = 0.0;  ///< circle-ellipse clearance of the committed states
  double setup_ms = 0.0;         ///< scene, OCP and NLP construction
  /// Planner::replan as a whole [ms]: setup, solve, evaluation and decision — what a loop
  /// that calls the planner waits for (the DDS loop's added latency is measured beyond it).
  double replan_ms = 0.0;
  double time_budget_s = 0.0;  ///< budget this solve was given [s]
  /// The iterations time_budget_s stood for (solver.budget_mode iterations),
  /// 0 in wall-clock mode.
  int iteration_budget = 0;
  /// The budget ran out: the solver stopped at it (status time_limit), or,
  /// in wall-clock mode, setup and solve together took longer than it (the
  /// plan came too late to be executed). Counted apart from other failures.
  bool deadline_missed = false;
};

/// A step without a plan at `time_s` (the solve did not run, or its inputs were unusable), saying
/// `why`: not accepted, with the configured horizon layout (N, k, no branches) and sample time,
/// so that everything that serializes a step (run log, DDS Plan) states the real k and 2k.
inline PlannerStep no_plan_step(const RunConfig& config, double time_s, const std::string& why) {
  PlannerStep step;
  step.time_s = time_s;
  step.solved = false;
  step.note = why;
  step.plan.layout = HorizonLayout{config.ocp.num_steps, config.ocp.pinned_steps, 0};
  step.plan.sample_time_s = config.ocp.sample_time_s;
  step.summary.solver = config.loop.solver;
  step.summary.message = why;
  return step;
}

/// What a planner carries from one replan to the next (its receding-horizon memory): the last
/// accepted plan, the warm start of the next solve with its multipliers and age, whether a solve
/// has been attempted (the first one's budget), the intersections it has learnt of and its object
/// filters. A planner rebuilt for an edited scenario in the middle of a run continues from the
/// previous planner's memory (Planner::adopt_memory).
struct PlannerMemory {
  std::optional<Plan> last_plan;
  std::optional<Plan> warm_plan;
  std::optional<DualWarmStart> warm_duals;
  int warm_age = 0;
  bool replanned = false;
  std::vector<bool> intersection_known;
  ObjectTracker tracker;
};

class Planner {
 public:
  /// Keeps a reference to `scenario` (routes, intersections, configuration).
  Planner(const Scenario& scenario, std::unique_ptr<Solver> solver,
          std::unique_ptr<DecisionFunction> decision = nullptr);

  const RunConfig& config() const { return config_; }
  const Route& route() const { return *route_; }  ///< the ego route (MPCC reference)
  int state_dim() const { return nx_; }
  static constexpr int input_dim() { return kMpccInputDim; }

  /// The MPCC state of a measured ego state (layout of Perception::ego_state) with s
  /// projected on the ego route near `s_hint`.
  std::vector<double> mpcc_state(const std::vector<double>& ego_state, double s_hint) const;

  /// Plans from the measured MPCC state `x0` with the k inputs `pinned`
  /// (k * 3 values) being executed while the solve runs.
  PlannerStep replan(double time_s, const std::vector<double>& x0,
                     const std::vector<double>& pinned, const Perception& perception);

  /// The last committed plan (accepted or continued), if any, as of the replan that committed it.
  const std::optional<Plan>& last_plan() const { return last_plan_; }
  /// Whether the next solve starts from a warm start (a previous plan or iterate).
  bool has_warm_start() const { return warm_plan_.has_value(); }

  /// Moves the planner's memory out; the planner is then as if newly made.
  PlannerMemory release_memory();
  /// Continues from `memory`, released by a planner of the same run for the scenario before an
  /// edit (sim/scenario_edit.h decides what stays valid):
  ///  - keep_warm_start false: the warm start and its multipliers are dropped, so the next solve
  ///    starts cold from the route-following rollout (cold_guess), and, a cold start needing
  ///    several times the iterations of a warm replan, it gets the first solve's budget
  ///    (loop.initial_time_budget_s, next_time_budget_s) as a run's first solve does;
  ///  - keep_multipliers false (with the warm start kept): only the multipliers are dropped;
  ///  - the objects named in `forget_objects` (moved by the edit) lose their filters
  ///    (ObjectTracker::forget): their next measurement starts them, as a new detection's does.
  /// The last accepted plan and the intersections learnt of are kept (the map cannot change).
  void adopt_memory(PlannerMemory memory, bool keep_warm_start, bool keep_multipliers,
                    const std::vector<std::string>& forget_objects);
  /// Budget [s] of the next solve: loop.initial_time_budget_s for the first
  /// one (before the ego engages), solver.time_budget_s afterwards; a zero
  /// solver budget stays zero (fallback tests).
  double next_time_budget_s() const { return time_budget_s(config_, !replanned_); }
  /// The same rule for any configuration: the budget [s] of a run's first
  /// solve (first = true) or of a later one.
  static double time_budget_s(const RunConfig& config, bool first) {
    if (!first || !(config.solver.time_budget_s > 0.0)) return config.solver.time_budget_s;
    return std::max(config.solver.time_budget_s, config.loop.initial_time_budget_s);
  }
  /// A steady input holding the current speed and following the route at s.
  std::vector<double> hold_input(const std::vector<double>& x) const;
  /// An input following the route from MPCC state x (curvature feed-forward
  /// plus lateral and heading feedback) with longitudinal acceleration
  /// `accel`, clipped so the vehicle stops at standstill.
  std::vector<double> route_following_input(const std::vector<double>& x, double accel) const;
  /// `count` Z-plan inputs (full braking, following the route) from MPCC
  /// state x, concatenated ({delta, a, s_dot} each).
  std::vector<double> z_plan_inputs(std::vector<double> x, int count) const;
  /// The MPCC state after applying `inputs` from x with the planner's model.
  std::vector<double> predict_state(std::vector<double> x,
                                    const std::vector<std::vector<double>>& inputs) const;

 private:
  /// replan() without its wall clock (replan_ms).
  PlannerStep replan_unclocked(double time_s, const std::vector<double>& x0,
                               const std::vector<double>& pinned, const Perception& perception);
  OcpScene build_scene(const std::vector<double>& x0, const Perception& perception,
                       DecisionResult* decision);
  Plan initial_guess(const std::vector<double>& x0, const std::vector<double>& pinned,
                     const OcpScene& scene) const;
  /// `old`'s inputs shifted by `shift` steps onto this replan (x0, then the pinned inputs, then
  /// old's inputs from k + shift on, beyond its horizon its last input without acceleration), one
  /// branch per maneuver of `scene`: the old branch of the same name, else old's preferred one
  /// (`source` receives the old branch of each). States are not filled in.
  Plan shifted_plan(const Plan& old, int shift, const std::vector<double>& x0,
                    const std::vector<double>& pinned, const OcpScene& scene,
                    std::vector<int>* source) const;
  /// Sets s to the route projection of the states from k + 1 on and s_dot to its increments.
  void project_progress(Plan* plan) const;
  /// The continuation of `old` shifted by `shift` (<= N - 2k) steps, committed segment from old
  /// branch `prefix_branch`, rolled out from x0 with the pinned inputs: a trajectory of the model.
  Plan continuation(const Plan& old, int shift, int prefix_branch, const std::vector<double>& x0,
                    const std::vector<double>& pinned, const OcpScene& scene) const;
  /// Tries the continuation of last_plan_ for this replan (each of its branches, the most
  /// preferred first); on success fills `step` (plan, evaluation, continued, note) and returns
  /// true.
  bool continue_last_plan(const OcpProblem& problem, const Plan& reference, PlannerStep* step);
  Plan cold_guess(const std::vector<double>& x0, const std::vector<double>& pinned,
                  const OcpScene& scene) const;
  double committed_clearance(const Plan& plan, const OcpScene& scene) const;

  const Scenario& scenario_;
  RunConfig config_;
  std::unique_ptr<Solver> solver_;
  std::unique_ptr<DecisionFunction> decision_;
  std::shared_ptr<const Route> route_;
  double speed_limit_mps_ = 0.0;
  /// The goal's states along the ego route (planner/goal_speed.h); empty without a goal.
  std::vector<GoalApproach> goal_approaches_;
  int nx_ = 0;
  std::optional<Plan> last_plan_;
  /// Time of the replan that committed last_plan_ [s] (its stage 0): a continuation starts
  /// (time_s - this) / t_s steps later, however many replans the loop made meanwhile.
  double last_plan_time_s_ = 0.0;
  /// Stages of last_plan_ (from its stage 0) that a solve planned; a continuation re-bases the
  /// plan k * age steps later and keeps that many fewer (what lies beyond was never planned).
  int last_plan_planned_ = 0;
  bool replanned_ = false;  ///< a solve has been attempted (the ego is engaged)
  /// Warm start of the next solve: the last accepted plan, or the last
  /// iterate of a solve that ran out of time or iterations (not executed, but
  /// closer to the current problem than an older plan), with its multipliers.
  /// `warm_age_` is the number of replans between the one that computed it
  /// and the next: the next replan shifts it by k * warm_age_ steps.
  std::optional<Plan> warm_plan_;
  std::optional<DualWarmStart> warm_duals_;
  int warm_age_ = 0;
  std::vector<bool> intersection_known_;  ///< merge point has come into sensor range
  ObjectTracker tracker_;                 ///< positions and accelerations of the perceived objects
};

}  // namespace dtmpc
