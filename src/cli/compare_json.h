#pragma once
// dtmpc compare, step 4: the results as one JSON document (--json FILE;
// docs/data/compare_*.json). JSON has no infinity: non-finite numbers are
// null.

#include <nlohmann/json.hpp>

#include "compare_request.h"
#include "compare_run.h"

namespace dtmpc::cli {

/// {command, scenario, planner, model, duration_s, time_budget_s,
///  instance_budget_s, tolerance, build, instances[], growth[], closed_loop[]}.
nlohmann::json compare_to_json(const CompareRequest& request, const CompareResults& results);

}  // namespace dtmpc::cli
