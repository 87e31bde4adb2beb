#pragma once
// The paper's qualitative claims (abstract and Section VII) as checks on
// closed-loop runs: each check states the claim, where the paper makes it,
// the measured numbers and whether they support it. `dtmpc report` puts one
// row per check into the claim table of docs/results.md; the behaviour tests
// (tests/results/claims_test.cc) run the same scenarios with the same
// overrides (claim_run_overrides()) and keep the passing rows passing.
//
// The checks read only the runs (RunResult) and the scenario's geometry; the
// thresholds are named constants below, stated in the table, never tuned per
// run. Runs are expected in the iterations budget mode
// (solver.budget_mode = "iterations"), so a check gives the same verdict on
// any machine and under any load.

#include <string>
#include <vector>

#include "dtmpc/eval/bench.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

/// One row of the claim table.
struct ClaimCheck {
  std::string claim;     ///< the paper's claim, in a few words
  std::string paper;     ///< where the paper makes it ("Sec. VII-C, Fig. 7a")
  std::string measured;  ///< the measured numbers the verdict rests on
  bool passed = false;
};

/// The overrides under which the claims are checked (besides
/// loop.planner): the replanning budget `time_budget_s` [s] counted in
/// solver iterations (solver.budget_mode = "iterations"), so that the runs do
/// not depend on the machine's load. The report uses 5 s (its default
/// --time-budget), i.e. at most solver.max_iterations per replan.
std::vector<std::string> claim_run_overrides(double time_budget_s);

/// A deceleration counts as smaller only by more than this [m/s²]
/// (claim "gentler deceleration" over the sensor ranges).
inline constexpr double kClaimDecelTolerance = 0.05;
/// The deceleration that marks the onset of braking [m/s²] (claim "earlier
/// deceleration"): the first tick whose executed acceleration is below -this.
inline constexpr double kClaimBrakingOnset = 1.0;
/// A chance margin counts as kept down to -this [m] (the solver's tolerance
/// on the exact-penalty slack).
inline constexpr double kClaimMarginTolerance = 0.01;
/// "About twice": dynamic / kinematic mean replanning time within
/// [kClaimRatioLow, kClaimRatioHigh] in every scenario of Table II (the
/// paper's ratios are 2.17, 2.17 and 2.17).
inline constexpr double kClaimRatioLow = 1.5;
inline constexpr double kClaimRatioHigh = 3.0;

/// Sec. VII-C, Fig. 7: DT-MPC "reacts more comfortably to the phantom":
/// smaller max deceleration and larger min speed than the conventional
/// planner on the same scenario.
ClaimCheck phantom_comfort_claim(const RunResult& dt, const RunResult& cv,
                                 const std::string& figure);

/// Sec. VII-C: "without compromising safety": in both runs no collision, no
/// tick on the fallback, every accepted plan's chance constraints kept
/// (min margin >= -kClaimMarginTolerance).
ClaimCheck phantom_safety_claim(const RunResult& dt, const RunResult& cv,
                                const std::string& figure);

/// Sec. VII-B: the decision is postponed: every replan is accepted and
/// carries at least two maneuver branches with weight > 0 (both stay
/// feasible; the perception never resolves which group exists), and the
/// branches coincide on the shared prefix 0..2k (largest distance reported).
ClaimCheck postponed_decision_claim(const RunResult& dt, const std::string& figure);

/// Sec. VII-B: "maintains a sufficient distance from all obstacles": no
/// collision, and the smallest true gap to a real obstacle is > 0.
ClaimCheck obstacle_safety_claim(const RunResult& dt, const std::string& figure);

/// Abstract / Sec. VII-B: less speed loss than the conventional planner:
/// v(0) - min v of DT-MPC below the conventional planner's.
ClaimCheck obstacle_speed_loss_claim(const RunResult& dt, const RunResult& cv,
                                     const std::string& figure);

/// Sec. VII-A, Fig. 8: a longer sensor range gives earlier and gentler
/// deceleration, monotone over `ranges` [m] (ascending, one run each): the
/// braking onset (kClaimBrakingOnset) lies no later on the path
/// (s - `merge_s_m`) and the max deceleration is not larger by more than
/// kClaimDecelTolerance than for the next shorter range.
ClaimCheck fov_claim(const std::vector<const RunResult*>& runs, const std::vector<double>& ranges,
                     double merge_s_m);

/// Sec. VII-D: the ego proceeds while keeping a yield option: the yield
/// constraint (stop before the merge point, OcpScene::yield_stop_s) is active
/// on some replans with yield weight > 0 before the ego reaches `merge_s_m`,
/// the ego passes the merge point, and there is no collision.
ClaimCheck right_of_way_proceeds_claim(const RunResult& dt, double merge_s_m);

/// Sec. VII-D / abstract: more comfortable than the conventional planner:
/// smaller max deceleration.
ClaimCheck right_of_way_comfort_claim(const RunResult& dt, const RunResult& cv);

/// Table II: the dynamic model costs about twice the kinematic one (mean
/// warm replanning time, rows with label "table2"). Not passed when a
/// scenario lacks either row.
ClaimCheck table2_claim(const std::vector<BenchRow>& rows);

/// The path position of the first tick decelerating harder than
/// kClaimBrakingOnset, relative to `merge_s_m` [m]; NaN if none.
double braking_onset_s(const RunResult& run, double merge_s_m);

}  // namespace dtmpc
