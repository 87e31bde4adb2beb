#pragma once
// Helpers for closed-loop behaviour tests: run a scenario file with overrides.
// Behaviour tests measure the budget in iterations (solver.budget_mode
// iterations), so a loaded CI machine cannot change their outcome, and give
// a generous one (2 s, i.e. max_iterations) so that they test the planner,
// not its budget; timing is measured by `dtmpc bench`.

#include <string>
#include <vector>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc::testing {

inline RunResult run_scenario(const std::string& name, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(),
                   {"solver.budget_mode=iterations", "solver.time_budget_s=2.0"});
  const Scenario scenario = load_scenario(name, overrides);
  return run_closed_loop(scenario);
}

inline RunResult run_planner(const std::string& name, const std::string& planner,
                             std::vector<std::string> overrides = {}) {
  overrides.push_back("loop.planner=\"" + planner + "\"");
  return run_scenario(name, overrides);
}

}  // namespace dtmpc::testing
