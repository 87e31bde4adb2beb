#pragma once
// The backend race: solvers compared on identical planning problems.
//
// One closed loop is driven by the reference backend (Ipopt by default). At
// every replan each rival backend solves the same problem — the same
// measured state x0, the same k pinned inputs, the same perception and time —
// with a Planner of its own (warm-started from its own previous plan, as a
// closed loop of that backend would be) and its own budget. Every solution is
// judged by the shared evaluator (evaluate_plan: cost by family, constraint
// violation; the verdict of the run log) and compared with the reference's
// plan by plan_position_distance_m. Comparing on the reference loop's
// problems, not on each backend's own closed loop, keeps the differences the
// solvers' alone: two loops that drift apart would compare different problems.
//
// Budgets: every backend solves with the run's solver.time_budget_s (and the
// loop's budget mode) unless RaceOptions::time_budget_s gives it another, so
// that a slower backend can be given the time to finish its solves. Whatever
// its solve budget, a backend "met the real-time budget" at a replan when its
// plan was accepted and its setup plus solve took at most the run's own
// wall-clock budget t_pin (Planner::time_budget_s of the unmodified
// configuration) — measured also in the iterations mode, where it does not
// change any outcome.
//
// Failures are results: a rival whose planner throws is a failed entry (status
// numerical_error, the note says why); a replan the reference could not attempt
// (a dropped or invalid perception frame) is not attempted by the rivals
// either (status not_run).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/planner/planner.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

struct RaceOptions {
  /// The backend that drives the closed loop and that plan distances refer
  /// to; "" is the first available backend of the registry.
  std::string reference;
  /// The backends that solve the reference loop's problems, in this order;
  /// empty is every other available backend of the registry, in its order.
  std::vector<std::string> rivals;
  /// Solve budget [s] per backend name instead of solver.time_budget_s (in
  /// the iterations mode converted with that backend's own iterations_per_s), for the
  /// reference too; > 0.
  std::map<std::string, double> time_budget_s;
};

/// One backend's solve of one replan's problem.
struct RaceEntry {
  std::string backend;
  PlannerStep step;  ///< as the planner returned it (deadline applied as the loop does)
  bool met_realtime_budget = false;
  /// plan_position_distance_m to the reference's plan [m] (0 for the
  /// reference itself), accepted or not (a rejected plan is the solve's
  /// candidate; `step.solved` says which); NaN when either solve did not run
  /// or nothing could be compared.
  double plan_distance_m = 0.0;
};

struct RaceReplan {
  int index = 0;
  double time_s = 0.0;
  double realtime_budget_s = 0.0;  ///< t_pin of this replan
  std::vector<RaceEntry> entries;  ///< the reference first, then the rivals
};

/// One backend over the replans raced so far.
struct RaceStanding {
  std::string backend;
  int replans = 0;     ///< replans raced
  int solved = 0;      ///< its solve ran (not skipped by a fault)
  int accepted = 0;    ///< its plan was accepted (PlannerStep::solved)
  int met_budget = 0;  ///< accepted within the real-time budget
  double solve_ms_median = 0.0, solve_ms_max = 0.0;  ///< over the solves that ran (0: none)
  /// Over the replans in which its plan and the reference's were both
  /// accepted (`common_replans` of them; for the reference, all it accepted):
  /// its mean weighted cost per family and in total, and the reference's mean
  /// total over the same replans — the same problems, so the two compare
  /// (NaN when there is none).
  int common_replans = 0;
  std::array<double, kNumCostFamilies> cost_by_family_mean{};
  double total_cost_mean = 0.0;
  double reference_total_cost_mean = 0.0;
  /// Largest constraint violation of its accepted plans (NaN: none accepted).
  double max_violation = 0.0;
  /// plan_distance_m over the replans where its plan and the reference's were
  /// both accepted: median and largest [m] (NaN: none).
  double plan_distance_median_m = 0.0, plan_distance_max_m = 0.0;
};

class SolutionRace {
 public:
  /// Resolves the reference and rivals against the registry and makes a
  /// planner per rival. Throws std::invalid_argument for an unknown or
  /// unavailable backend, a backend listed twice or as its own rival, or a
  /// budget <= 0 or for a backend not in the race.
  SolutionRace(const Scenario& scenario, RaceOptions options);
  ~SolutionRace();
  SolutionRace(const SolutionRace&) = delete;
  SolutionRace& operator=(const SolutionRace&) = delete;

  /// The scenario the closed loop must run: `scenario` with loop.solver =
  /// the reference and the reference's budget applied.
  const Scenario& loop_scenario() const { return *loop_scenario_; }
  const std::string& reference() const { return reference_; }
  /// The reference, then the rivals (fixed at construction; any thread).
  const std::vector<std::string>& backends() const { return names_; }

  /// Races replan `index` of `run` (the loop of loop_scenario(), e.g. from a
  /// ReplanCallback): every rival solves its problem. Call once per replan,
  /// in order.
  RaceReplan race(const RunResult& run, int index);

  /// Per backend (the order of backends()), over the replans raced so far.
  std::vector<RaceStanding> standings() const;

 private:
  struct Rival;
  struct Tally;
  std::unique_ptr<Scenario> loop_scenario_;
  RunConfig realtime_config_;  ///< the unmodified configuration (its t_pin)
  std::string reference_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<Rival>> rivals_;
  std::vector<Tally> tallies_;  ///< reference first
  bool attempted_ = false;      ///< a replan of the reference ran a solve
};

/// One raced replan as JSON: {"index", "t_s", "realtime_budget_s", "reference",
/// "entries": [{"backend", "status", "accepted", "note", "solve_ms",
/// "setup_ms", "iterations", "time_budget_s", "iteration_budget",
/// "met_realtime_budget", "plan_distance_m", "verdict" (the run log's verdict:
/// cost_by_family, max_violation, ...), "max_violation_by_family"}]}.
/// `tolerance` is solver.constraint_tolerance (of the verdict).
nlohmann::json race_replan_to_json(const RaceReplan& replan, const std::string& reference,
                                   double tolerance);
/// The standings as JSON: [{"backend", "replans", "solved", "accepted",
/// "met_budget", "solve_ms_median", "solve_ms_max", "common_replans",
/// "cost_by_family_mean" {family: value}, "total_cost_mean",
/// "reference_total_cost_mean", "max_violation", "plan_distance_median_m",
/// "plan_distance_max_m"}] (NaN as null).
nlohmann::json race_standings_to_json(const std::vector<RaceStanding>& standings);

}  // namespace dtmpc
