// dtmpc report — regenerates docs/results.md and its figures (dtmpc/results/generate_report.h).

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "dtmpc/results/generate_report.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "args.h"
#include "commands.h"

#ifndef DTMPC_SOURCE_DIR
#error "DTMPC_SOURCE_DIR must name the source tree (its include/dtmpc is scanned)"
#endif

namespace dtmpc::cli {

int report_command(int argc, char** argv, int first) {
  ArgParser p("report",
              "Regenerate OUT-DIR/results.md and OUT-DIR/figures/*.svg: closed-loop runs of the\n"
              "paper's scenarios (phantom detection, two obstacle groups, limited field of view,\n"
              "rule-violating vehicle), the Table II analogue and the map from paper equations to\n"
              "code. A full report takes a few minutes (most of it the benchmark). Files are\n"
              "written atomically, results.md last; on failure the old results.md is untouched.");
  p.option("out-dir", "DIR", "directory of results.md (figures go to DIR/figures)", "docs");
  p.option("bench-json", "FILE",
           "read the Table II rows from FILE (written by `dtmpc bench --json FILE`) instead of "
           "running the benchmark");
  p.flag("skip-bench", "leave out the benchmark (the section says how to produce it)");
  p.flag("quick", "smoke run: at most 3 s per scenario and 1 s per benchmark case");
  p.option("source-dir", "DIR", "source tree whose include/dtmpc headers are scanned",
           DTMPC_SOURCE_DIR);
  p.option("time-budget", "SECONDS",
           "replanning budget of the report's runs (solver.time_budget_s); 0 keeps the "
           "scenarios' real-time budget, which makes the figures depend on the machine's load",
           "5");
  p.flag("wall-clock",
         "measure the replanning budget in wall-clock time instead of solver iterations "
         "(solver.budget_mode wall_clock: the figures then depend on the machine's load)");
  p.option("paper", "FILE.tex", "also list the paper's labels that no header cites");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;

  ReportOptions o;
  o.out_dir = p.get("out-dir");
  o.source_dir = p.get("source-dir");
  o.bench_json = p.maybe("bench-json").value_or("");
  o.skip_bench = p.has("skip-bench");
  o.quick = p.has("quick");
  o.paper_tex = p.maybe("paper").value_or("");
  o.time_budget_s = p.get_double("time-budget");
  o.deterministic = !p.has("wall-clock");
  if (!(o.time_budget_s >= 0.0)) throw UsageError("--time-budget must be >= 0");
  if (o.skip_bench && !o.bench_json.empty()) {
    throw UsageError("--skip-bench and --bench-json exclude each other");
  }
  // The command as the generated document states it: paths relative to the working directory
  // (the repository root when run as documented), and a file outside it by its name only, so no
  // machine's path and no file a clone lacks is committed.
  o.command_line = "dtmpc report";
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    std::error_code ec;
    if (!arg.empty() && arg.front() != '-' && std::filesystem::exists(arg, ec)) {
      const std::filesystem::path rel = std::filesystem::proximate(arg, ec);
      if (!ec) {
        const bool outside = !rel.empty() && *rel.begin() == "..";
        arg = outside ? rel.filename().generic_string() : rel.generic_string();
      }
    }
    o.command_line += " " + arg;
  }
  const bool quiet = p.has("quiet");
  try {
    const ReportSummary s = generate_report(o, [&](const std::string& line) {
      if (!quiet) std::cerr << line << "\n";
    });
    std::cout << "dtmpc report: " << s.files.size() << " files written (" << s.files.back()
              << ") in " << std::lround(s.wall_time_s) << " s\n";
    for (const std::string& n : s.notes) std::cout << "  note: " << n << "\n";
  } catch (const ScenarioError& e) {
    std::cerr << "dtmpc report: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "dtmpc report: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dtmpc report: failed, results.md not written: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace dtmpc::cli
