// dtmpc bench — replanning times: Table II analogue and scaling rows.

#include "dtmpc/eval/bench.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "dtmpc/io/atomic_file.h"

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
      "quote medians, and run on an otherwise idle machine.");
  p.option("json", "FILE", "also write the rows as JSON (atomically)");
  p.option("only", "table2|scaling", "run only one group of rows");
  p.option("duration", "SECONDS",
           "simulate each case for this long instead of its scenario duration");
  if (!p.parse(argc, argv, first)) return 0;
  std::vector<BenchCase> cases = default_bench_cases();
  if (auto only = p.maybe("only")) {
    std::vector<BenchCase> kept;
    for (const BenchCase& c : cases) {
      const bool is_table = c.label == "table2";
      if ((*only == "table2") == is_table) kept.push_back(c);
    }
    if (*only != "table2" && *only != "scaling")
      throw UsageError("--only expects table2 or scaling");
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
    std::fprintf(stderr, "[%zu/%zu] %s %s N=%d%s ...", i + 1, cases.size(), c.scenario.c_str(),
                 c.model.c_str(), c.num_steps,
                 c.objects >= 0 ? (" objects=" + std::to_string(c.objects)).c_str() : "");
    std::fflush(stderr);
    BenchRow row = run_bench_case(c);
    std::fprintf(stderr, " median %.1f ms, max %.1f ms\n", row.median_ms, row.max_ms);
    rows.push_back(row);
    json.push_back(bench_row_to_json(row));
  }
  std::cout << bench_table_markdown(rows);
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
