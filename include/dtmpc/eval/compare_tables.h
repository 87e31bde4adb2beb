#pragma once
// The backend comparison's results (eval/compare.h) as Markdown tables (plot::Table), for
// `dtmpc compare` and docs/solvers.md. Non-finite numbers print "n/a".

#include <string>

#include "dtmpc/eval/compare.h"

namespace dtmpc {

/// Single instances: one row per (N, backend) with the backend's status,
/// time and iterations and the evaluator's cost, violation, chance margin
/// and clearance.
std::string instance_table(const CompareResults& results);
/// Growth with the horizon: one row per backend (empty string without
/// growth rows).
std::string growth_table(const CompareRequest& request, const CompareResults& results);
/// Closed loops: one row per backend (empty string without closed loops).
std::string loop_table(const CompareRequest& request, const CompareResults& results);

/// The three tables, each under a one-line caption.
std::string compare_tables_markdown(const CompareRequest& request, const CompareResults& results);

}  // namespace dtmpc
