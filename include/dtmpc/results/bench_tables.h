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

}  // namespace dtmpc
