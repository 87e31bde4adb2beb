// dtmpc bench — replanning times: Table II analogue and scaling rows.

#include "dtmpc/eval/bench.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "dtmpc/io/atomic_file.h"
#include "dtmpc/io/strict_json.h"
#include "dtmpc/results/bench_tables.h"
#include "dtmpc/results/iteration_rates.h"
#include "dtmpc/scenario/config.h"

#include "args.h"
#include "build_info.h"
#include "commands.h"

namespace dtmpc::cli {

int bench_command(int argc, char** argv, int first) {
  ArgParser p(
      "bench",
      "Measure warm replanning times in closed loop: 4 vehicle models x {s_shape_free,\n"
      "s_shape_two_groups, corner_180_two_groups} (the paper's Table II), plus scaling rows\n"
      "for N in {30, 60, 120} and 1 / 4 / 16 objects. Times are wall clock on this machine;\n"
      "quote medians, and run on an otherwise idle machine. --only backends runs the backend\n"
      "comparison instead (Ipopt and riccati_ipm side by side: kinematic M = 2, N = 60 pair,\n"
      "growth in N and M, the dynamic model on every scenario; docs/solvers.md).");
  p.option("json", "FILE", "also write the rows as JSON (atomically)");
  p.option("only", "table2|scaling|backends", "run only one group of rows");
  p.option("tables", "FILE",
           "run nothing: print the backend-comparison tables of the rows in FILE (as --json "
           "wrote them)");
  p.option("rates", "FILE",
           "run nothing: print each backend's iteration rate for the iterations budget mode from "
           "the backends_pair rows in FILE (as --only backends --json wrote them): Ipopt's "
           "ipopt.iterations_per_s times the backend's speed per iteration against Ipopt; with "
           "--json, write the rates there");
  p.option("duration", "SECONDS",
           "simulate each case for this long instead of its scenario duration");
  if (!p.parse(argc, argv, first)) return 0;
  if (auto file = p.maybe("rates")) {
    std::vector<IterationRate> rates;
    const double reference = RunConfig{}.ipopt.iterations_per_s;
    try {
      rates = iteration_rates(bench_rows_from_json(read_json_file(*file)), reference);
    } catch (const std::exception& e) {
      throw UsageError(*file + ": " + e.what());
    }
    std::cout << "Iteration rates from " << *file << " (reference: ipopt at " << reference
              << " iterations/s)\n\n"
              << iteration_rates_markdown(rates);
    if (auto out = p.maybe("json")) {
      nlohmann::json doc = iteration_rates_json(rates, reference);
      doc["source"] = *file;
      write_file_atomically(*out, doc.dump(1) + "\n");
      std::cout << "rates written to " << *out << "\n";
    }
    return 0;
  }
  if (auto file = p.maybe("tables")) {
    std::vector<BenchRow> rows;
    try {
      rows = bench_rows_from_json(read_json_file(*file));
    } catch (const std::exception& e) {
      throw UsageError(*file + ": " + e.what());
    }
    const std::string md = backend_comparison_markdown(rows);
    if (md.empty()) throw UsageError(*file + ": no backends_* rows (dtmpc bench --only backends)");
    std::cout << md;
    return 0;
  }
  std::vector<BenchCase> cases = default_bench_cases();
  if (p.maybe("only") && *p.maybe("only") == "backends") {
    cases = backend_bench_cases();
  } else if (auto only = p.maybe("only")) {
    std::vector<BenchCase> kept;
    for (const BenchCase& c : cases) {
      const bool is_table = c.label == "table2";
      if ((*only == "table2") == is_table) kept.push_back(c);
    }
    if (*only != "table2" && *only != "scaling")
      throw UsageError("--only expects table2, scaling or backends");
    cases = kept;
  }
  const double duration = p.has("duration") ? p.get_double("duration") : 0.0;
  if (p.has("duration") && !(duration > 0.0)) throw UsageError("--duration must be > 0");
  std::vector<BenchRow> rows;
  nlohmann::json json = nlohmann::json::array();
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < cases.size(); ++i) {
    BenchCase c = cases[i];
    c.duration_s = duration;
    std::fprintf(stderr, "[%zu/%zu] %s %s %s N=%d%s%s ...", i + 1, cases.size(), c.scenario.c_str(),
                 c.model.c_str(), c.solver.c_str(), c.num_steps,
                 c.objects >= 0 ? (" objects=" + std::to_string(c.objects)).c_str() : "",
                 c.maneuvers >= 1 ? (" M=" + std::to_string(c.maneuvers)).c_str() : "");
    std::fflush(stderr);
    BenchRow row = run_bench_case(c);
    std::fprintf(stderr, " median %.1f ms, max %.1f ms\n", row.median_ms, row.max_ms);
    rows.push_back(row);
    json.push_back(bench_row_to_json(row));
  }
  std::cout << bench_table_markdown(rows);
  if (p.maybe("only") && *p.maybe("only") == "backends") {
    std::cout << "\n" << backend_comparison_markdown(rows);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "\n" << rows.size() << " cases in " << total << " s; " << program_build_info();
  if (auto out = p.maybe("json")) {
    nlohmann::json doc = {{"rows", json}, {"build", program_build_info()}};
    write_file_atomically(*out, doc.dump(1) + "\n");
    std::cout << "rows written to " << *out << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
