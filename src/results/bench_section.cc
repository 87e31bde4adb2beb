// 5. Replanning times, the Table II analogue (sections.h).

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/plot/table.h"
#include "dtmpc/results/bench_tables.h"

#include "markdown_cells.h"
#include "sections.h"

namespace dtmpc::results {

void bench_section(Document& doc, const ReportOptions& options, const std::vector<BenchRow>& rows,
                   const std::string& source, const std::string& build) {
  std::string& md = doc.md();
  md += "## 5. Replanning times (Table II analogue)\n\n";
  if (options.skip_bench) {
    md +=
        "Not produced in this report (`--skip-bench`). To include it, run the benchmark on an "
        "otherwise idle machine and regenerate:\n\n"
        "```sh\n"
        "dtmpc bench --json bench.json      # minutes; Table II and scaling rows\n"
        "dtmpc report --bench-json bench.json\n"
        "```\n\n"
        "or run `dtmpc report` without `--skip-bench` to benchmark as part of the report.\n\n";
    return;
  }
  md +=
      "Warm replanning times per closed-loop replan (the first, cold solve excluded), "
      "measured on this machine: " +
      source +
      ". Wall clock including scene and NLP setup; quote medians and compare with "
      "care on a shared machine.\n\n";
  md += table2_markdown(rows) + "\n";
  md +=
      "The paper's values for comparison (Intel i7-4710MQ, CppAD / Ipopt; avg / max ms): point "
      "mass 21.25 / 23.16, 50.78 / 75.21, 57.68 / 91.86; kinematic 26.73 / 39.95, 53.38 / "
      "91.76, 56.82 / 83.66; linear kinematic 27.08 / 33.55, 67.37 / 759.09, 69.19 / 183.52; "
      "dynamic 57.91 / 85.95, 115.84 / 194.49, 123.24 / 184.21.\n\n";
  const std::string scaling = scaling_markdown(rows);
  if (!scaling.empty()) {
    md +=
        "Scaling rows (kinematic model): horizon length N on `s_shape_two_groups` and number "
        "of parked cars on the `s_shape_free` road.\n\n" +
        scaling + "\n";
  }
  if (!build.empty()) {
    md += "Build of the benchmarked binary:\n\n```\n" + build + (build.back() == '\n' ? "" : "\n") +
          "```\n\n";
  }
  for (const BenchRow& r : rows) {
    if (r.failures > 0 || r.collisions > 0) {
      doc.note("bench " + r.bench.label + " " + r.bench.scenario + " " + r.bench.model +
               " N=" + std::to_string(r.bench.num_steps) + ": " + std::to_string(r.failures) +
               " failed replans, " + std::to_string(r.collisions) + " collisions.");
    }
  }
}

}  // namespace dtmpc::results
