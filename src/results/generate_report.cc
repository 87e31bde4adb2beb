// `dtmpc report` (generate_report.h): the runs, the benchmark, the document
// and its atomic writing, figures first and results.md last.

#include "dtmpc/results/generate_report.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dtmpc/core/version.h"
#include "dtmpc/eval/bench.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/table.h"
#include "dtmpc/results/bench_tables.h"
#include "dtmpc/results/claims.h"
#include "dtmpc/results/equation_map.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/library_versions.h"

#include "document.h"
#include "markdown_cells.h"
#include "run_record.h"
#include "sections.h"

namespace dtmpc {
namespace {

namespace fs = std::filesystem;
using plot::format_fixed;
using plot::Table;
using results::bench_section;
using results::Document;
using results::FigureFile;
using results::fixed;
using results::fov_section;
using results::md_code;
using results::obstacle_section;
using results::phantom_section;
using results::Runner;
using results::RunRecord;
using results::RunSpec;
using results::t_intersection_section;

std::string run_summary_table(const std::vector<const RunRecord*>& runs) {
  Table t(
      {"run", "collisions", "min true gap [m]", "min chance margin [m]", "max decel [m/s²]",
       "replans", "solver failures", "fallback ticks", "median solve [ms]",
       "replans over " +
           (runs.empty() ? std::string("budget")
                         : plot::format_number(1e3 * runs.front()->realtime_budget_s, 4) + " ms"),
       "wall [s]"});
  for (const RunRecord* r : runs) {
    const RunSummary& s = r->result.summary;
    t.add_row({md_code(r->command), std::to_string(s.collisions), fixed(s.min_true_gap_m, 2),
               fixed(s.min_chance_margin_m, 2), fixed(s.max_decel_mps2, 2),
               std::to_string(s.replans), std::to_string(s.solver_failures),
               std::to_string(s.fallback_steps), fixed(s.solve_ms_median, 1),
               std::to_string(r->over_realtime_budget), fixed(r->wall_time_s, 1)});
  }
  return t.to_markdown();
}

/// Relative path from `from_dir` to `to` ('/' separated, ending in '/' for
/// directories), for links in results.md.
std::string relative_link(const fs::path& to, const fs::path& from_dir) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(to), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(from_dir), ec);
  std::string rel = a.lexically_relative(b).generic_string();
  if (rel.empty() || rel == ".") return "";
  return rel + "/";
}

// What is read before any run, so that a bad input fails in seconds: the
// equation scan, the paper's labels and the bench file; and the output
// directories, created.
struct Inputs {
  std::vector<EquationRef> equations;
  std::vector<std::string> paper_labels;
  std::vector<BenchRow> bench_rows;
  std::string bench_source;  ///< where the rows come from, for the document
  std::string bench_build;   ///< build of the benchmarked binary
  fs::path out_dir;
  fs::path fig_dir;
};

Inputs read_inputs(const ReportOptions& options) {
  Inputs in;
  in.equations = scan_equation_labels(options.source_dir);
  if (!options.paper_tex.empty()) {
    std::ifstream file(options.paper_tex, std::ios::binary);
    if (!file) throw std::runtime_error("report: cannot read the paper " + options.paper_tex);
    std::ostringstream text;
    text << file.rdbuf();
    in.paper_labels = paper_equation_labels(text.str());
  }
  if (!options.bench_json.empty()) {
    const nlohmann::json doc = read_json_file(options.bench_json);
    try {
      in.bench_rows = bench_rows_from_json(doc);
    } catch (const std::exception& e) {
      throw std::runtime_error(options.bench_json + ": " + e.what());
    }
    if (doc.contains("build") && doc.at("build").is_string()) {
      in.bench_build = doc.at("build").get<std::string>();
    }
    in.bench_source = "rows read from " + md_code(options.bench_json) + " (written by " +
                      md_code("dtmpc bench --json") + ")";
  }
  in.out_dir = fs::path(options.out_dir);
  in.fig_dir = in.out_dir / "figures";
  std::error_code ec;
  fs::create_directories(in.fig_dir, ec);
  if (ec || !fs::is_directory(in.fig_dir)) {
    throw std::runtime_error("report: cannot create " + in.fig_dir.string() +
                             (ec ? ": " + ec.message() : ""));
  }
  return in;
}

// Sensor ranges of the limited field-of-view runs [m].
const std::vector<double> kFovRanges = {20.0, 30.0, 50.0, 70.0};

// The report's closed-loop runs in document order: phantom cleared and
// persistent (DT-MPC, conventional each), the two obstacle-group scenarios
// (DT-MPC, then conventional), one limited-fov run per kFovRanges, the T
// intersection (DT-MPC, conventional).
constexpr int kFirstFovRun = 8;
std::vector<RunRecord> run_scenarios(const ReportOptions& options, const ReportProgress& progress) {
  const int total_runs = kFirstFovRun + static_cast<int>(kFovRanges.size()) + 2;
  Runner runner(options, progress, total_runs);
  const std::string dt = "loop.planner=dt";
  const std::string cv = "loop.planner=conventional";
  std::vector<RunSpec> specs = {{"phantom_cleared", {dt}},    {"phantom_cleared", {cv}},
                                {"phantom_persistent", {dt}}, {"phantom_persistent", {cv}},
                                {"s_shape_two_groups", {dt}}, {"corner_180_two_groups", {dt}},
                                {"s_shape_two_groups", {cv}}, {"corner_180_two_groups", {cv}}};
  for (double r : kFovRanges) {
    specs.push_back(
        {"limited_fov_intersection", {dt, "sensor.range_m=" + plot::format_number(r, 6)}});
  }
  specs.push_back({"t_intersection_rule_violation", {dt}});
  specs.push_back({"t_intersection_rule_violation", {cv}});
  // Every scenario (and defaults.json) is read before the first run, so all
  // runs of one report share one configuration even if the files change.
  std::vector<RunRecord> records;
  for (const RunSpec& spec : specs) records.push_back(runner.prepare(spec));
  for (RunRecord& r : records) runner.execute(r);
  return records;
}

// Runs default_bench_cases() (unless skipped or read from a file) into `in`.
void run_benchmark(const ReportOptions& options, const ReportProgress& progress, Inputs* in) {
  if (options.skip_bench || !options.bench_json.empty()) return;
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  std::vector<BenchCase> cases = default_bench_cases();
  for (size_t i = 0; i < cases.size(); ++i) {
    BenchCase c = cases[i];
    if (options.quick) c.duration_s = ReportOptions::kQuickBenchDuration;
    say("[bench " + std::to_string(i + 1) + "/" + std::to_string(cases.size()) + "] " + c.label +
        " " + c.scenario + " " + c.model + " N=" + std::to_string(c.num_steps) +
        (c.objects >= 0 ? " objects=" + std::to_string(c.objects) : "") + " ...");
    in->bench_rows.push_back(run_bench_case(c));
    say("      median " + format_fixed(in->bench_rows.back().median_ms, 1) + " ms, max " +
        format_fixed(in->bench_rows.back().max_ms, 1) + " ms");
  }
  in->bench_source =
      "run by this report (`dtmpc bench` equivalent" +
      std::string(options.quick
                      ? ", quick: " + plot::format_number(ReportOptions::kQuickBenchDuration, 3) +
                            " s per case"
                      : "") +
      ")";
  in->bench_build = build_info();
}

// Sections 1-6 in order (records as run_scenarios() returns them).
void write_sections(Document& doc, const std::vector<RunRecord>& records,
                    const ReportOptions& options, const Inputs& in) {
  std::vector<const RunRecord*> fov;
  for (size_t i = 0; i < kFovRanges.size(); ++i) fov.push_back(&records[kFirstFovRun + i]);
  phantom_section(doc, records[0], records[1], records[2], records[3]);
  doc.section("2. Postponing decisions: two groups of uncertain obstacles",
              "Paper Sec. VII-B, appendix Figs. 10-11. Only group_a exists; the perception "
              "reports every obstacle with existence 0.5, so F_DT weights one branch per group "
              "equally. All obstacles are in g_crc on the shared prefix 0..2k, after which each "
              "branch considers only its own group.");
  obstacle_section(doc, records[4], "paper Fig. 10");
  obstacle_section(doc, records[5], "paper Fig. 11");
  fov_section(doc, fov, kFovRanges);
  const size_t t_run = kFirstFovRun + kFovRanges.size();
  t_intersection_section(doc, records[t_run], records[t_run + 1]);
  bench_section(doc, options, in.bench_rows, in.bench_source, in.bench_build);
  doc.section("6. Paper equations in the code",
              "Generated by scanning the doc comments of `include/dtmpc/**/*.h` for paper labels "
              "(`eq:...`, `equ:...`, `Lemma N`); each row names the declaration that follows the "
              "comment.");
  doc.md() += equation_map_markdown(
      in.equations, relative_link(fs::path(options.source_dir), in.out_dir), in.paper_labels);
}

// The ego route's merge point of the scenario's first intersection of
// `kind` [m]; 0 when there is none.
double merge_s(const Scenario& sc, IntersectionSpec::Kind kind) {
  for (const IntersectionSpec& x : sc.intersections) {
    if (x.kind == kind) return x.ego_merge_s_m;
  }
  return 0.0;
}
double yield_merge_s(const Scenario& sc) { return merge_s(sc, IntersectionSpec::Kind::kYield); }
double right_of_way_merge_s(const Scenario& sc) {
  return merge_s(sc, IntersectionSpec::Kind::kRightOfWay);
}

// The claim table: one row per qualitative claim of the abstract and
// Section VII (results/claims.h), with the commands that produced the
// numbers. A failing row is also an observation (doc.claim). In a quick
// report the runs are cut short and no verdict is given.
std::string claims_section(Document& doc, const std::vector<RunRecord>& records,
                           const ReportOptions& options, const Inputs& in) {
  const auto run = [&](size_t i) -> const RunResult& { return records[i].result; };
  const auto cmds = [&](std::initializer_list<size_t> runs) {
    std::vector<const RunRecord*> list;
    for (size_t i : runs) list.push_back(&records[i]);
    return results::run_list(list);
  };
  struct Row {
    ClaimCheck check;
    std::string commands;
  };
  std::vector<Row> rows;
  rows.push_back({phantom_comfort_claim(run(0), run(1), "Fig. 7a"), cmds({0, 1})});
  rows.push_back({phantom_safety_claim(run(0), run(1), "Fig. 7a"), cmds({0, 1})});
  rows.push_back({phantom_comfort_claim(run(2), run(3), "Fig. 7b"), cmds({2, 3})});
  rows.push_back({phantom_safety_claim(run(2), run(3), "Fig. 7b"), cmds({2, 3})});
  const char* figs[] = {"Fig. 10", "Fig. 11"};
  for (size_t g = 0; g < 2; ++g) {
    rows.push_back({postponed_decision_claim(run(4 + g), figs[g]), cmds({4 + g})});
    rows.push_back({obstacle_safety_claim(run(4 + g), figs[g]), cmds({4 + g})});
    rows.push_back(
        {obstacle_speed_loss_claim(run(4 + g), run(6 + g), figs[g]), cmds({4 + g, 6 + g})});
  }
  std::vector<const RunResult*> fov;
  std::vector<const RunRecord*> fov_records;
  for (size_t i = 0; i < kFovRanges.size(); ++i) {
    fov.push_back(&run(kFirstFovRun + i));
    fov_records.push_back(&records[kFirstFovRun + i]);
  }
  rows.push_back({fov_claim(fov, kFovRanges, yield_merge_s(records[kFirstFovRun].scenario)),
                  results::run_list(fov_records)});
  const size_t t_run = kFirstFovRun + kFovRanges.size();
  const double merge = right_of_way_merge_s(records[t_run].scenario);
  rows.push_back({right_of_way_proceeds_claim(run(t_run), merge), cmds({t_run})});
  rows.push_back(
      {right_of_way_comfort_claim(run(t_run), run(t_run + 1)), cmds({t_run, t_run + 1})});
  if (!in.bench_rows.empty()) {
    rows.push_back(
        {table2_claim(in.bench_rows), options.bench_json.empty()
                                          ? std::string("`dtmpc bench` (run by this report)")
                                          : md_code("dtmpc bench --json " + options.bench_json)});
  }
  Table t({"claim", "paper", "measured", "verdict", "command"});
  int passed = 0;
  for (const Row& r : rows) {
    const std::string verdict = options.quick    ? "not checked (quick)"
                                : r.check.passed ? "pass"
                                                 : "**fail**";
    passed += r.check.passed ? 1 : 0;
    t.add_row({r.check.claim, r.check.paper, r.check.measured, verdict, r.commands});
    if (!r.check.passed)
      doc.claim("claim not reproduced: " + r.check.claim + " (" + r.check.measured + ").");
  }
  std::string md = "## Claims of the paper\n\n";
  md +=
      "One row per qualitative claim of the abstract and Section VII, checked on the runs of this "
      "report (results/claims.h states each check and its thresholds; " +
      md_code("tests/results/claims_test.cc") +
      " reruns the scenarios with the same overrides and keeps the passing rows passing). ";
  if (!options.quick) {
    md += std::to_string(passed) + " of " + std::to_string(rows.size()) +
          " rows pass; docs/paper-fidelity.md diagnoses the others from the per-replan logs.";
  }
  md += "\n\n" + t.to_markdown() + "\n";
  return md;
}

// Notes on the runs' health (replans over the real-time budget, collisions,
// near misses, violated chance constraints, failed replans) and the runs'
// summaries. `budget_ms` is the scenarios' real-time budget.
void health_notes(Document& doc, const std::vector<const RunRecord*>& all,
                  const ReportOptions& options, double budget_ms, ReportSummary* summary) {
  int over_budget = 0, replans = 0;
  for (const RunRecord* r : all) {
    over_budget += r->over_realtime_budget;
    replans += r->result.summary.replans;
  }
  if (over_budget > 0 && options.time_budget_s > 0.0) {
    doc.note(std::to_string(over_budget) + " of " + std::to_string(replans) +
             " replans took longer than the scenarios' real-time budget (" +
             plot::format_number(budget_ms, 4) +
             " ms) on this machine; with that budget (`--time-budget 0`) " +
             (options.deterministic
                  ? "a replan may take at most " +
                        std::to_string(static_cast<int>(std::floor(
                            budget_ms * 1e-3 * iterations_per_s(all.front()->result.config)))) +
                        " iterations, and one that needs more is rejected and the vehicle brakes "
                        "on its Z-plan."
                  : std::string("they would have been rejected and the vehicle would have braked "
                                "on its Z-plan instead.")));
  }
  for (const RunRecord* r : all) {
    const RunSummary& s = r->result.summary;
    summary->runs.push_back({r->command, s.collisions, s.solver_failures, s.fallback_steps,
                             s.min_true_gap_m, s.min_chance_margin_m, s.max_decel_mps2,
                             s.solve_ms_median, r->over_realtime_budget, r->wall_time_s});
    if (s.collisions > 0) {
      doc.note(md_code(r->command) + ": " + std::to_string(s.collisions) + " collision(s).");
    }
    if (s.collisions == 0 && s.min_true_gap_m < ReportOptions::kNearMissGap) {
      doc.note(md_code(r->command) + ": near miss, the ego came within " +
               fixed(s.min_true_gap_m, 2) + " m of a real agent.");
    }
    if (s.min_chance_margin_m < -0.01) {
      doc.note(md_code(r->command) +
               ": an accepted plan violated a chance constraint on its "
               "committed segment (min margin " +
               fixed(s.min_chance_margin_m, 2) + " m; the slack of the exact penalty was used).");
    }
    if (s.solver_failures > 0 || s.fallback_steps > 0) {
      doc.note(md_code(r->command) + ": " + std::to_string(s.solver_failures) +
               " failed replans, " + std::to_string(s.fallback_steps) + " ticks on the Z-plan.");
    }
  }
}

// Title, provenance, budget and quick-report paragraphs and the
// Observations section; `first` is a run whose configuration is quoted.
std::string document_head(const ReportOptions& options, const RunRecord& first,
                          const std::vector<std::string>& notes) {
  const RunConfig& config = first.result.config;
  std::string md;
  md += "# dtmpc results\n\n";
  md += "<!-- Generated by `dtmpc report`; do not edit by hand: rerun it instead. -->\n\n";
  md += "Generated by " + md_code(options.command_line) + " with dtmpc " + kVersion +
        ". Every figure comes from closed-loop runs of the shipped scenarios " +
        "(perception noise, scripted agents, replanning every k steps); the caption of each gives "
        "the equivalent `dtmpc run` command. Planner model " +
        md_code(std::string(to_string(config.loop.planner_model))) + ", solver " +
        md_code(config.loop.solver) +
        ", t_s = " + plot::format_number(config.ocp.sample_time_s, 3) +
        " s, N = " + std::to_string(config.ocp.num_steps) + ".\n\n";
  if (options.time_budget_s > 0.0) {
    md += "The runs use a replanning budget of " + plot::format_number(options.time_budget_s, 4) +
          " s (`--set solver.time_budget_s`) instead of the scenarios' real-time " +
          plot::format_number(1e3 * first.realtime_budget_s, 4) + " ms" +
          (options.deterministic
               ? std::string(
                     ", counted in solver iterations (`--set solver.budget_mode=iterations`: " +
                     plot::format_number(iterations_per_s(first.result.config), 4) +
                     " iterations per second of budget (the backend's rate, `" +
                     first.result.config.loop.solver +
                     ".iterations_per_s`), capped by solver.max_iterations = " +
                     std::to_string(first.result.config.solver.max_iterations) +
                     "), so the runs are the same on any machine and under any load")
               : std::string(" of wall-clock time")) +
          " (a replan over the budget is rejected and the vehicle brakes on its Z-plan); the "
          "table of all runs at the end counts the replans whose wall-clock time exceeded the "
          "real-time budget on this machine.\n\n";
  }
  if (options.quick) {
    md += "> **Quick report** (`--quick`): every run is cut to at most " +
          plot::format_number(ReportOptions::kQuickDuration, 3) +
          " s of simulated time, so the curves end early. Rerun without `--quick` for the full "
          "document.\n\n";
  }
  md += "## Observations\n\n";
  if (notes.empty()) {
    md +=
        "No anomalies were detected: no collisions, no failed replans and the qualitative "
        "checks against the paper hold.\n\n";
  } else {
    md += "Automatic checks against the paper's qualitative claims and the runs' health:\n\n";
    for (const std::string& n : notes) md += "- " + n + "\n";
    md += "\n";
  }
  return md;
}

}  // namespace

ReportSummary generate_report(const ReportOptions& options, const ReportProgress& progress) {
  if (options.source_dir.empty()) {
    throw std::invalid_argument("report: source_dir (the tree with include/dtmpc) is required");
  }
  if (options.skip_bench && !options.bench_json.empty()) {
    throw std::invalid_argument("report: skip_bench and bench_json exclude each other");
  }
  const auto t_start = std::chrono::steady_clock::now();

  // Everything that can fail cheaply first, then the runs and the benchmark.
  Inputs in = read_inputs(options);
  const std::vector<RunRecord> records = run_scenarios(options, progress);
  run_benchmark(options, progress, &in);

  // The document.
  Document doc(options.quick);
  write_sections(doc, records, options, in);
  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) all.push_back(&r);
  ReportSummary summary;
  const RunRecord& first = records.front();
  health_notes(doc, all, options, 1e3 * first.realtime_budget_s, &summary);
  const std::string claims = claims_section(doc, records, options, in);
  std::string md = document_head(options, first, doc.notes());
  md += claims;
  md += doc.md();
  md += "## All runs\n\n" + run_summary_table(all) + "\n";
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  md += "Report generated in " + format_fixed(elapsed, 0) + " s.\n";

  // Write: figures first, results.md last.
  for (const FigureFile& f : doc.figures()) {
    const fs::path p = in.fig_dir / f.name;
    plot::write_svg_atomically(p.string(), f.svg);
    summary.files.push_back(p.string());
  }
  const fs::path results = in.out_dir / "results.md";
  write_file_atomically(results.string(), md);
  summary.files.push_back(results.string());
  summary.bench_rows = static_cast<int>(in.bench_rows.size());
  summary.notes = doc.notes();
  summary.wall_time_s = elapsed;
  if (progress) {
    progress("wrote " + std::to_string(doc.figures().size()) + " figures and " + results.string());
  }
  return summary;
}

}  // namespace dtmpc
