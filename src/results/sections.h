#pragma once
// The paper sections of docs/results.md. Each appends its Markdown (heading,
// paper reference, figures with captions that name the `dtmpc run` commands,
// tables) to the Document and records notes: doc.note() for the runs' health,
// doc.claim() where a run contradicts the paper's qualitative claim (skipped
// in a quick report). None of them writes files or runs the planner.

#include <limits>
#include <string>
#include <vector>

#include "dtmpc/eval/bench.h"
#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/table.h"
#include "dtmpc/results/generate_report.h"

#include "document.h"
#include "run_record.h"

namespace dtmpc::results {

// The plot names every section draws with.
using plot::Figure;
using plot::format_fixed;
using plot::Point;
using plot::Series;
using plot::Table;

/// A missing value: a gap in a figure, "—" in a table.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// 1. Phantom detection (paper Sec. VII-C, Fig. 7a/7b): speed profiles of
/// DT-MPC and the conventional planner, cleared and persistent phantom.
void phantom_section(Document& doc, const RunRecord& dt_cleared, const RunRecord& cv_cleared,
                     const RunRecord& dt_persistent, const RunRecord& cv_persistent);

/// 2. One scenario of two obstacle groups (paper Sec. VII-B, appendix Figs.
/// 10-11): the map with the executed path and the plan branches at three
/// replan instants. The section heading is the caller's.
void obstacle_section(Document& doc, const RunRecord& r, const std::string& paper_ref);

/// 3. Limited field of view (paper Sec. VII-A, Fig. 8): one run per sensor
/// range (`ranges`, [m], in the order of `runs`).
void fov_section(Document& doc, const std::vector<const RunRecord*>& runs,
                 const std::vector<double>& ranges);

/// 4. Right-of-way intersection with a rule-violating vehicle (paper Sec.
/// VII-D): speeds, the crossing probability and the yield branch's weight.
void t_intersection_section(Document& doc, const RunRecord& dt, const RunRecord& cv);

/// 5. Replanning times (the Table II analogue) from `rows`; `source` says
/// where the rows come from, `build` the build of the benchmarked binary.
void bench_section(Document& doc, const ReportOptions& options, const std::vector<BenchRow>& rows,
                   const std::string& source, const std::string& build);

}  // namespace dtmpc::results
