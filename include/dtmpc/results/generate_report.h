#pragma once
// `dtmpc report`: regenerates docs/results.md and its figures from closed-loop
// runs of the shipped scenarios, so every number and curve in the document can
// be reproduced with one command (and changes when the planner changes):
//
//   1. phantom_cleared / phantom_persistent: executed speed of DT-MPC and the
//      conventional planner over time, with max deceleration, min speed and
//      max |jerk| (paper Sec. VII-C, Fig. 7a/7b);
//   2. s_shape_two_groups / corner_180_two_groups: equal-aspect maps with the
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
//
// Failure behaviour: everything is computed in memory first; the SVG files are
// then written atomically one by one and results.md last, so a failed report
// (exception from a run, an unreadable bench file, an unwritable directory)
// never leaves a half-written results.md: the previous one stays untouched.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/eval/bench.h"

namespace dtmpc {

// ---------------------------------------------------------------------------
// Paper equations in the code

/// One declaration (or header comment) that cites a paper label.
struct EquationRef {
  enum class Kind {
    kFunction,       ///< a free or member function (template or not)
    kType,           ///< struct, class, union or enum
    kVariable,       ///< a field, constant or variable
    kEnumerator,     ///< an enumerator (documented with a trailing ///<)
    kAlias,          ///< using X = ...;
    kHeaderComment,  ///< a plain // comment at the top of the file (no declaration)
  };
  /// As the paper writes it: eq:<name>, equ:<name> or "Lemma <n>".
  std::string label;
  /// Qualified by the enclosing classes ("Route::frenet_to_cartesian"); several
  /// declarators of one declaration are joined ("s_m, d_m"); empty for
  /// kHeaderComment.
  std::string name;
  Kind kind = Kind::kFunction;
  std::string header;  ///< path relative to the scanned source tree, '/' separated
  int line = 0;        ///< 1-based line of the declared name (of the comment for kHeaderComment)
  /// The doc comment opens with the label ("/// eq:<name> — ..."): the
  /// declaration is the label's implementation rather than a mention.
  bool leading = false;
};

std::string_view to_string(EquationRef::Kind kind);

/// The paper labels cited in `text`, in order of appearance, without
/// duplicates: eq:<name> and equ:<name> ([A-Za-z0-9_] names), and lemmas:
/// "Lemma <n>" gives "Lemma <n>"; a range "Lemma <a>-<b>" and the pairs
/// "Lemma <a> and Lemma <b>", "Lemma <a> and <b>" give each lemma from a to b.
/// (Doc comments cite labels literally, so examples here use placeholders.)
std::vector<std::string> equation_labels_in(std::string_view text);

/// Scans one header's source text. A doc comment is a run of lines starting
/// with "///" (not "///<"); it belongs to the declaration that starts on the
/// next line (a template header is skipped). A trailing "///<" comment
/// belongs to the declaration on its own line. The leading block of plain "//"
/// comments of the file gives kHeaderComment entries. Comments, string and
/// character literals are skipped when tracking the enclosing classes.
/// `header` labels the results.
std::vector<EquationRef> scan_header_equations(std::string_view text, const std::string& header);

/// Scans every *.h below `source_dir`/include/dtmpc (recursively). Header
/// paths are relative to `source_dir` ("include/dtmpc/uncertainty/braking.h").
/// Sorted by label (eq/equ labels by name, then lemmas by number), header and
/// line. Throws std::runtime_error if the directory does not exist or a header
/// cannot be read.
std::vector<EquationRef> scan_equation_labels(const std::string& source_dir);

/// The eq:/equ: labels defined with \label{...} in a LaTeX source and the
/// lemmas ("Lemma <n>", numbered by \begin{lemma} in order), in
/// order of appearance.
std::vector<std::string> paper_equation_labels(std::string_view tex);

/// The markdown section body: one table row per (label, declaration), with
/// links `link_prefix` + header + "#L" + line (e.g. link_prefix "../" from
/// docs/). Labels that only header comments cite are listed after the table;
/// when `paper_labels` is not empty, the paper labels that no header cites are
/// listed as well.
std::string equation_map_markdown(const std::vector<EquationRef>& refs,
                                  const std::string& link_prefix,
                                  const std::vector<std::string>& paper_labels = {});

// ---------------------------------------------------------------------------
// Replanning-time tables

/// The inverse of bench_row_to_json() for a document {"rows": [...], ...} as
/// `dtmpc bench --json` writes it. Every key bench_row_to_json() writes is
/// required (BenchRow::bench.duration_s is not stored and reads as 0). Throws
/// std::runtime_error naming the row index and key on a missing key or a
/// value of the wrong type, and when "rows" is missing or not an array.
std::vector<BenchRow> bench_rows_from_json(const nlohmann::json& document);

/// The paper's Table II layout: one row per vehicle model (point mass,
/// kinematic, linear kinematic, dynamic), per scenario (S-shaped free,
/// S-shaped, 180-degree corner) the average and maximum warm replanning time
/// [ms]; a second table gives the medians and median iterations of the same
/// cells. Only rows labelled "table2" are used; missing cells print "—", and
/// without any such row the result is one sentence saying so.
std::string table2_markdown(const std::vector<BenchRow>& rows);

/// The scaling rows (every label other than "table2"): horizon N and number
/// of objects against NLP size, median / avg / max ms, iterations, replans
/// over t_pin and failures. Empty without such rows.
std::string scaling_markdown(const std::vector<BenchRow>& rows);

// ---------------------------------------------------------------------------
// The report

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
