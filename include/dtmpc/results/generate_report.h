#pragma once
// `dtmpc report`: regenerates docs/results.md and its figures from closed-loop
// runs of the shipped scenarios, so every number and curve in the document can
// be reproduced with one command (and changes when the planner changes):
//
//   0. the claim table: one row per qualitative claim of the abstract and
//      Section VII with the measured numbers, pass/fail and the commands
//      (results/claims.h);
//   1. phantom_cleared / phantom_persistent: executed speed of DT-MPC and the
//      conventional planner over time, with max deceleration, min speed and
//      max |jerk|, the executed acceleration and each plan's smallest chance
//      margin (paper Sec. VII-C, Fig. 7a/7b);
//   2. s_shape_two_groups / corner_180_two_groups (and their conventional
//      runs, for the claim table): equal-aspect maps with the
//      corridor, the obstacles in their group colours (real: solid, not real:
//      dashed), the executed path and, at three replan instants, the plan
//      branches in their maneuver colours with the shared prefix 0..2k drawn
//      distinctly (paper Sec. VII-B, appendix Figs. 10-11);
//   3. limited_fov_intersection: speed over the path position relative to the
//      merge point for sensor ranges 20 / 30 / 50 / 70 m, and the map (paper
//      Sec. VII-A, Fig. 8);
//   4. t_intersection_rule_violation: speed over time with the activation of
//      the yield constraint shaded, and the crossing probability and the
//      weight of the yield branch (paper Sec. VII-D);
//   5. the Table II analogue (models x scenarios, avg / max ms, plus median
//      and iterations) and the scaling rows, from default_bench_cases() or from
//      the JSON that `dtmpc bench --json FILE` wrote;
//   6. the map from paper equation labels (eq:..., equ:..., Lemma N) to the
//      declarations whose doc comments cite them, scanned from the headers.
// Sections 5 and 6 are made by bench_tables.h and equation_map.h, which can
// be used on their own.
//
// Failure behaviour: everything is computed in memory first; the SVG files are
// then written atomically one by one and results.md last, so a failed report
// (exception from a run, an unreadable bench file, an unwritable directory)
// never leaves a half-written results.md: the previous one stays untouched.

#include <functional>
#include <string>
#include <vector>

namespace dtmpc {

struct ReportOptions {
  /// Directory of results.md; figures go to <out_dir>/figures/. Both are
  /// created when missing.
  std::string out_dir = "docs";
  /// Source tree whose include/dtmpc/**/*.h are scanned for equation labels;
  /// the links in results.md point there (relative to out_dir). Required.
  std::string source_dir;
  /// Read the Table II rows from this `dtmpc bench --json` file instead of
  /// running the benchmark.
  std::string bench_json;
  /// Leave the benchmark out: the Table II section says how to produce it.
  bool skip_bench = false;
  /// Smoke run: every scenario simulated for at most kQuickDuration, benchmark
  /// cases for kQuickBenchDuration. The document says it is a quick report.
  bool quick = false;
  /// Wall-clock budget per replan [s] for the report's runs (the override
  /// solver.time_budget_s, shown in every command). A replan over the budget
  /// is rejected and the vehicle brakes on its Z-plan, so with the scenarios'
  /// real-time budget (0.2 s) the figures would change with the machine's
  /// load; the generous default keeps them reproducible, and results.md
  /// counts the replans that exceeded the scenario's own budget. 0 keeps the
  /// scenarios' budget.
  double time_budget_s = 5.0;
  /// Count that budget in solver iterations (solver.budget_mode =
  /// "iterations", shown in every command) rather than wall-clock time, so
  /// that the runs, the figures and the claim table are the same on any
  /// machine and under any load. `dtmpc report --wall-clock` clears it.
  bool deterministic = true;
  /// Optional LaTeX source of the paper: lists its labels that no header cites.
  std::string paper_tex;
  /// The command line shown in the document's header ("dtmpc report ...").
  std::string command_line = "dtmpc report";

  static constexpr double kQuickDuration = 3.0;  ///< [s]
  /// A run whose ego came closer than this to a real agent is listed [m].
  static constexpr double kNearMissGap = 0.5;
  static constexpr double kQuickBenchDuration = 1.0;  ///< [s]
};

/// A one-line behaviour summary of one closed-loop run of the report.
struct ReportRunSummary {
  std::string command;  ///< the equivalent `dtmpc run ...` command
  int collisions = 0;
  int solver_failures = 0;
  int fallback_ticks = 0;
  double min_true_gap_m = 0.0;
  double min_chance_margin_m = 0.0;
  double max_decel_mps2 = 0.0;
  double solve_ms_median = 0.0;
  /// Replans slower than the scenario's own solver.time_budget_s.
  int over_realtime_budget = 0;
  double wall_time_s = 0.0;
};

struct ReportSummary {
  std::vector<std::string> files;  ///< written, results.md last
  std::vector<ReportRunSummary> runs;
  int bench_rows = 0;              ///< rows in the Table II section (0 with skip_bench)
  std::vector<std::string> notes;  ///< anomalies also listed in results.md (collisions, ...)
  double wall_time_s = 0.0;
};

/// Receives one line of progress (no trailing newline), e.g. for stderr.
using ReportProgress = std::function<void(const std::string&)>;

/// Runs everything and writes <out_dir>/figures/*.svg and <out_dir>/results.md
/// (see the failure behaviour above). Throws std::invalid_argument for unusable
/// options (empty source_dir, skip_bench together with bench_json),
/// ScenarioError for a scenario that does not load and std::runtime_error for
/// anything else that fails.
ReportSummary generate_report(const ReportOptions& options, const ReportProgress& progress = {});

}  // namespace dtmpc
