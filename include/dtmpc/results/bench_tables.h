#pragma once
// Replanning-time tables of docs/results.md (section 5): the paper's Table II
// layout and the scaling rows, from BenchRow values that `dtmpc bench` ran or
// wrote with --json.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/eval/bench.h"

namespace dtmpc {

/// The inverse of bench_row_to_json() for a document {"rows": [...], ...} as
/// `dtmpc bench --json` writes it. Every key bench_row_to_json() writes is
/// required but those of the backend comparison (maneuvers, maneuvers_max,
/// setup_ms, derivative_ms, linear_algebra_ms, restorations), which take
/// BenchRow's defaults when absent (BenchRow::bench.duration_s is not stored
/// and reads as 0). Throws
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

/// The backend comparison of docs/solvers.md from the rows of
/// backend_bench_cases() (labels backends_*): the kinematic M = 2, N = 60
/// pair (median, max, ratio to Ipopt's median, setup / derivative / linear
/// algebra split), growth in N and in M (medians and the factor per
/// doubling) and the dynamic model's max per scenario against t_pin. Empty
/// without such rows; a cell without data prints "—".
std::string backend_comparison_markdown(const std::vector<BenchRow>& rows);

/// The scaling rows (every label other than "table2" and backends_*): horizon N and number
/// of objects against NLP size, median / avg / max ms, iterations, replans
/// over t_pin and failures. Empty without such rows.
std::string scaling_markdown(const std::vector<BenchRow>& rows);

}  // namespace dtmpc
