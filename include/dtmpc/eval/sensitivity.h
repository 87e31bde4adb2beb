#pragma once
// The sensitivity study (`dtmpc sensitivity`): DT-MPC against the conventional planner on each
// scenario of a spec, over a grid of configuration cells (one --set list each) and measurement-
// noise seeds (sensor.seed = 1..n). Per cell it reports the paired difference
// Δ = DT-MPC − conventional of the max deceleration and the min speed on the same seed (negative
// Δ max decel and positive Δ min v favour DT-MPC): a Markdown table, an SVG figure and every
// run's numbers as JSON, per scenario.
//
// Spec (JSON, strict: unknown keys and wrong types are errors naming the file and the JSON
// pointer; nothing is run):
//   {"scenarios": ["phantom_cleared", ...],    scenario names or paths, at least one
//    "seeds": 10,                              sensor.seed = 1..seeds, in [1, 1000]
//    "set": ["key=value", ...],                overrides of every run (optional)
//    "cells": [{"label": "...", "set": [...]}, ...]}   at least one, labels distinct
// Runs are in the budget mode the scenario and the overrides give (the spec says
// "solver.budget_mode=iterations" to make them reproduce on any machine).

#include <functional>
#include <string>
#include <vector>

#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

/// Seeds per cell at most (a spec is a study, not a campaign).
inline constexpr int kMaxSensitivitySeeds = 1000;

struct SensitivityCell {
  std::string label;             ///< non-empty, distinct within the spec
  std::vector<std::string> set;  ///< the cell's overrides, after the spec's own
};

struct SensitivitySpec {
  std::vector<std::string> scenarios;  ///< names or paths, at least one
  int seeds = 10;                      ///< sensor.seed = 1..seeds
  std::vector<std::string> set;        ///< overrides of every run
  std::vector<SensitivityCell> cells;  ///< at least one
};

/// Reads and checks a spec file. Throws JsonError naming the file, the JSON pointer and the
/// reason (unknown key, wrong type, missing "scenarios" or "cells", seeds out of range, a
/// duplicate label). Scenarios and overrides are checked by check_sensitivity_spec().
SensitivitySpec read_sensitivity_spec(const std::string& file);

/// The overrides of one run: the spec's set, the cell's set, loop.planner=`planner`
/// ("dt" or "conventional") and sensor.seed=`seed`, in this order (later ones win).
std::vector<std::string> sensitivity_overrides(const SensitivitySpec& spec,
                                               const SensitivityCell& cell,
                                               const std::string& planner, int seed);

/// Loads every (scenario, cell) configuration of `spec` once (with the DT planner and seed 1),
/// so that a typo fails before the first run: throws the scenario loader's error.
void check_sensitivity_spec(const SensitivitySpec& spec);

/// What one closed-loop run contributes (from its RunSummary). A value that the run does not
/// define (no replan solved) is NaN or ±inf and is left out of the medians.
struct SensitivityOutcome {
  double max_decel_mps2 = 0.0;
  double min_speed_mps = 0.0;
  double min_chance_margin_m = 0.0;
  int collisions = 0;
  int fallback_ticks = 0;
  int solver_failures = 0;
};

SensitivityOutcome sensitivity_outcome(const RunSummary& summary);

/// One cell's runs, per seed in seed order: dt[i] and conventional[i] share seed i + 1.
struct SensitivityCellResult {
  std::vector<SensitivityOutcome> dt, conventional;
};

/// The numbers of one cell's table row: medians over the seeds of the finite values (NaN when
/// there is none), Δ = DT − conventional per seed.
struct SensitivityCellSummary {
  double dt_max_decel_median = 0.0, conventional_max_decel_median = 0.0;
  double delta_max_decel_median = 0.0;
  double delta_max_decel_min = 0.0, delta_max_decel_max = 0.0;  ///< NaN without seeds
  int seeds_dt_decelerates_less = 0;  ///< seeds with DT max decel < conventional's
  int seeds = 0;
  double dt_min_speed_median = 0.0, conventional_min_speed_median = 0.0;
  double delta_min_speed_median = 0.0;
  int collisions_dt = 0, collisions_conventional = 0;
  int fallback_dt = 0, fallback_conventional = 0;
};

/// Throws std::invalid_argument when dt and conventional differ in length.
SensitivityCellSummary summarize_sensitivity_cell(const SensitivityCellResult& result);

/// The three files of one scenario: <stem>.json (every run), <stem>.md (the table, with
/// "**Partial: k of n cells done.**" while cells are missing) and <stem>.svg (Δ max decel per
/// seed and its median per cell). `results` holds the first results.size() cells of the spec.
struct SensitivityReport {
  std::string stem;  ///< file name stem of the scenario (path stem)
  std::string json;
  std::string markdown;
  std::string svg;
};

SensitivityReport sensitivity_report(const std::string& scenario, const SensitivitySpec& spec,
                                     const std::vector<SensitivityCellResult>& results,
                                     const std::string& command);

/// Writes <out_dir>/<stem>.{json,md,svg}, each atomically (io/atomic_file.h).
void write_sensitivity_report(const std::string& out_dir, const SensitivityReport& report);

/// Progress of run_sensitivity(); either member may be empty.
struct SensitivityProgress {
  /// After both planners ran one seed: runs done of all runs, and their outcomes.
  std::function<void(int done, int total, const std::string& scenario, const SensitivityCell& cell,
                     int seed, const SensitivityOutcome& dt,
                     const SensitivityOutcome& conventional)>
      on_seed;
  /// After a scenario's files were rewritten with `cells_done` cells.
  std::function<void(const std::string& scenario, int cells_done, int cells)> on_written;
};

/// Runs the study, one run at a time (per scenario, cell and seed: DT, then conventional), and
/// rewrites the scenario's files in `out_dir` (which must exist) after each cell, so a study
/// stopped early keeps the cells done. `command` is quoted in the Markdown and the JSON.
void run_sensitivity(const SensitivitySpec& spec, const std::string& out_dir,
                     const std::string& command, const SensitivityProgress& progress = {});

}  // namespace dtmpc
