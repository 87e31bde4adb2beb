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

}  // namespace dtmpc::cli
