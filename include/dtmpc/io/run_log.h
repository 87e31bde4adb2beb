#pragma once
// The JSON log of a closed-loop run (`dtmpc run --out FILE.json`):
//   "scenario", "planner", "model", "solver", "config" (the full run configuration),
//   "steps": one entry per replan — time, measured ego state, pinned inputs,
//     every plan branch (maneuver name, weight, states, inputs; branches share
//     their first 2k + 1 support points), the Z-plan with its stop-position
//     sigma, the maneuver weights, each chance-constraint margin [m] per
//     support point, the minimum circle-ellipse clearance, solver status,
//     iterations and times, whether the plan was accepted;
//   "trajectory": the executed motion per tick (t_s);
//   "summary": the RunSummary metrics (see sim/closed_loop.h).

#include <nlohmann/json.hpp>

#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

nlohmann::json summary_to_json(const RunSummary& summary);
nlohmann::json step_to_json(const PlannerStep& step, int state_dim);
nlohmann::json run_to_json(const RunResult& run);

}  // namespace dtmpc
