#pragma once
// Options shared by the subcommands that run scenarios (run, compare, bench,
// report): planner, model, solver and configuration overrides.

#include <ostream>
#include <string>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

#include "args.h"

namespace dtmpc::cli {

void add_run_options(ArgParser& p);
/// Loads the scenario named by the positional SCENARIO (or `fallback`) with
/// --set overrides and the --planner/--model/--solver shortcuts applied.
Scenario load_configured_scenario(const ArgParser& p, const std::string& fallback);
void print_summary(std::ostream& out, const RunSummary& s);
/// "0.2 s wall-clock" or "50 iterations (standing for 0.2 s at 250 iterations/s; deterministic)".
std::string budget_description(const SolverOptions& o);

}  // namespace dtmpc::cli
