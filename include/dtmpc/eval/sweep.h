#pragma once
// The seed sweep (`dtmpc sweep`): the same scenarios over many measurement-noise seeds
// (sensor.seed), one closed-loop run at a time, with counts of the replans that failed and why
// (infeasible, at or near standstill, stopped at the budget, too late, otherwise) and a check
// that the plans of the moving vehicle meet the configured contouring bounds on the hard rows.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

/// Hard contouring rows start after support point 2k + this (the soft rows right after the
/// safety rows: internal::kSoftContouringStagesAfterSafety of src/ocp/ocp_builder_impl.h).
inline constexpr int kSweepSoftContouringStagesAfterSafety = 5;

/// What the sweep counts, for one run or summed over runs (add()).
struct SweepCounts {
  int runs = 0;
  int replans = 0;
  int infeasible = 0;                  ///< status infeasible
  int infeasible_near_standstill = 0;  ///< of them at a measured speed < kNearStandstillMps
  int time_limit = 0;                  ///< stopped at the budget
  int late = 0;                        ///< finished after the deadline (wall-clock mode)
  int other_failures = 0;              ///< not accepted for any other reason
  int max_iterations = 0;              ///< of them, status max_iterations (solver.max_iterations)
  int collisions = 0;
  int moving_replans = 0;        ///< accepted replans at >= kNearStandstillMps
  int moving_widened = 0;        ///< of them, those whose hard g_cnt bounds were widened
  double moving_excess_m = 0.0;  ///< largest excess over the configured bounds, hard rows [m]
  int continued = 0;             ///< rejected replans whose previous plan continued
  int z_plan_ticks = 0;          ///< ticks executed from the Z-plan
  int full_braking_ticks = 0;    ///< of them at the Z-plan's full deceleration
  int crc_violating = 0;         ///< committed plans violating a g_crc row (> 1e-3)
  double crc_max = 0.0;          ///< the largest g_crc violation of a committed plan (1 - D)

  /// Sums the counts; moving_excess_m and crc_max are the larger of the two.
  void add(const SweepCounts& c);
  int deadline_misses() const { return time_limit + late; }
  /// Every replan that was not accepted (each counted once, under one reason).
  int rejected() const { return infeasible + time_limit + late + other_failures; }
};

/// Seeds from a list of seeds and ranges ("1-20", "3,5,11-13"): each seed >= 0, a range lo-hi
/// with lo <= hi and at most 10000 apart, in the order given (duplicates kept). Throws
/// std::invalid_argument (the message quotes `text`) on anything else or an empty list.
std::vector<int> parse_seed_list(const std::string& text);

/// The counts of one closed-loop run of `scenario` (its route gives the contouring errors).
SweepCounts count_sweep_run(const RunResult& run, const Scenario& scenario);

/// {runs, replans, infeasible, infeasible_near_standstill, time_limit, late, deadline_misses,
///  other_failures, max_iterations, rejected, collisions, moving_replans, moving_widened,
///  moving_max_excess_m, continued, z_plan_ticks, full_braking_ticks, crc_violating_plans,
///  crc_max_violation}.
nlohmann::json sweep_counts_json(const SweepCounts& c);

/// The Markdown table of `dtmpc sweep`: a header, one row per scenario, the row "all" with
/// `total`, and the legend paragraph after a blank line.
std::string sweep_table_markdown(const std::vector<std::string>& scenarios,
                                 const std::vector<SweepCounts>& per_scenario,
                                 const SweepCounts& total);

struct SweepResult {
  std::vector<SweepCounts> per_scenario;  ///< in the order of the scenarios
  SweepCounts total;
  /// {seeds, overrides, backend, budget_mode, time_budget_s, iterations_per_s, iteration_budget,
  ///  sigma_position_m, runs: [counts + scenario + seed], totals: {<scenario>: counts, all}}:
  /// the budget fields are those of the first scenario's configuration (the backend's rate,
  /// solve_options() of scenario/config.h; iteration_budget 0 in the wall-clock mode).
  nlohmann::json json;
};

/// After each run: runs done of all, the scenario, the seed and its counts.
using SweepProgress = std::function<void(int done, int total, const std::string& scenario, int seed,
                                         const SweepCounts& counts)>;

/// Runs every scenario (name or path, commonroad::load_any_scenario) with every seed: the
/// overrides, then sensor.seed=<seed>. Throws the loader's error for a scenario or override.
SweepResult run_sweep(const std::vector<std::string>& scenarios, const std::vector<int>& seeds,
                      const std::vector<std::string>& overrides,
                      const SweepProgress& progress = {});

/// The backend comparison of several sweeps (documents as SweepResult::json): one row per
/// document, in the order given, with its backend, sensor.sigma_position_m, iteration budget and
/// the totals of all its runs (runs, replans, rejected, time limit, max iterations, infeasible,
/// other failures, continued, Z-plan ticks, full braking ticks, collisions), then a legend
/// paragraph after a blank line. Throws std::invalid_argument naming document i and the key that
/// is missing or of the wrong type.
std::string sweep_comparison_markdown(const std::vector<nlohmann::json>& sweeps);

}  // namespace dtmpc
