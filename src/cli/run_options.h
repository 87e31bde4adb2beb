#pragma once
// Options shared by the subcommands that run scenarios (run, compare, bench,
// report): planner, model, solver and configuration overrides.

#include <ostream>
#include <string>
#include <vector>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

#include "args.h"

namespace dtmpc::cli {

void add_run_options(ArgParser& p);
/// --planning-problem, --existence-probability, --default-speed-limit: how a
/// CommonRoad file is imported (commonroad::ImportOptions).
void add_commonroad_options(ArgParser& p);
commonroad::ImportOptions commonroad_import_options(const ArgParser& p);
/// The --set overrides, then the --planner/--model/--sim-model/--solver shortcuts as overrides
/// (later ones win).
std::vector<std::string> run_option_overrides(const ArgParser& p);
/// Loads the scenario named by the positional SCENARIO (or `fallback`) with
/// --set overrides and the --planner/--model/--solver shortcuts applied. A
/// CommonRoad file (.xml) is imported with the options of
/// add_commonroad_options() when `p` has them, and its import warnings are
/// printed on standard error.
Scenario load_configured_scenario(const ArgParser& p, const std::string& fallback);
void print_summary(std::ostream& out, const RunSummary& s);
/// "0.2 s wall-clock" or "50 iterations (standing for 0.2 s at 250 iterations/s; deterministic)".
std::string budget_description(const SolverOptions& o);

}  // namespace dtmpc::cli
