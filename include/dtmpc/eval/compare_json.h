#pragma once
// The backend comparison's results (eval/compare.h) as one JSON document (`dtmpc compare
// --json FILE`; docs/data/compare_*.json). JSON has no infinity: non-finite numbers are null.

#include <string>

#include <nlohmann/json.hpp>

#include "dtmpc/eval/compare.h"

namespace dtmpc {

/// {command, scenario, planner, model, duration_s, time_budget_s,
///  instance_budget_s, tolerance, build, instances[], growth[], closed_loop[]}; `build` is the
/// program's build description (the libraries and versions it links).
nlohmann::json compare_to_json(const CompareRequest& request, const CompareResults& results,
                               const std::string& build);

}  // namespace dtmpc
