// dtmpc run — closed-loop simulation of one scenario with a JSON log.

#include <cmath>
#include <cstdio>
#include <iostream>

#include "dtmpc/io/atomic_file.h"
#include "dtmpc/io/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "args.h"
#include "commands.h"
#include "run_options.h"

namespace dtmpc::cli {

int run_command(int argc, char** argv, int first) {
  ArgParser p("run",
              "Simulate SCENARIO in closed loop (perception noise, scripted agents, the planner\n"
              "replanning every k steps) and print a summary; --out writes the full JSON log.\n"
              "Without SCENARIO the built-in default phantom_cleared runs.");
  p.positional("SCENARIO", "scenario name (see scenarios/) or path to a scenario .json file",
               false);
  add_run_options(p);
  p.option("out", "FILE.json",
           "write the JSON log (steps, trajectory, summary) atomically to FILE");
  p.flag("quiet", "no progress output");
  p.flag("deterministic",
         "measure each replan's budget in solver iterations instead of wall-clock time (the "
         "same as --set solver.budget_mode=iterations): the run then gives the same result on "
         "any machine and under any load");
  if (!p.parse(argc, argv, first)) return 0;

  Scenario scenario = load_configured_scenario(p, "phantom_cleared");
  if (p.has("deterministic")) scenario.config.solver.budget_mode = BudgetMode::kIterations;
  const bool quiet = p.has("quiet");
  std::cout << "dtmpc run: " << scenario.name << " (" << to_string(scenario.config.loop.planner)
            << " planner, " << to_string(scenario.config.loop.planner_model) << " model, "
            << scenario.config.loop.solver << ", " << scenario.config.loop.duration_s << " s)\n"
            << "  budget per replan: " << budget_description(scenario.config.solver) << "\n";
  double next_report = 1.0;
  const RunResult run = run_closed_loop(scenario, [&](double t, double duration) {
    if (quiet || t + 1e-9 < next_report) return;
    std::fprintf(stderr, "  t = %4.1f / %.1f s\n", t, duration);
    next_report = std::floor(t) + 1.0;
  });
  print_summary(std::cout, run.summary);
  if (const auto out = p.maybe("out")) {
    write_file_atomically(*out, run_log_text(scenario, run));
    std::cout << "log written to " << *out << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
