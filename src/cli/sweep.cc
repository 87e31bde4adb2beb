// dtmpc sweep — the same scenarios over many measurement-noise seeds, one run at a time, with
// counts of the replans that failed and why (the counts and the table: dtmpc/eval/sweep.h).

#include "dtmpc/eval/sweep.h"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/io/strict_json.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "args.h"
#include "commands.h"
#include "run_options.h"

namespace dtmpc::cli {
namespace {

std::vector<std::string> parse_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int sweep_command(int argc, char** argv, int first) {
  ArgParser p("sweep",
              "Run scenarios over measurement-noise seeds (sensor.seed), one run at a time, and\n"
              "count per scenario the replans that Ipopt (or the chosen backend) ended as\n"
              "infeasible (in total and near standstill, measured speed < 1 m/s), that stopped\n"
              "at their budget (time limit), that finished too late (wall-clock mode only) and\n"
              "that failed otherwise; for the accepted replans of the moving vehicle, how many\n"
              "had their contouring bounds widened (planner/braking_reference.h) and the\n"
              "largest excess of a planned state over the configured bounds on the hard rows.\n"
              "The budget is measured in iterations unless --wall-clock is given, so the\n"
              "counts reproduce on any machine and under any load.");
  p.option("seeds", "LIST", "seeds and ranges, e.g. 1-20 or 3,5,11-13", "1-20");
  p.option("scenarios", "LIST",
           "comma-separated scenario names or paths (default: every scenario of the scenario "
           "directory)");
  add_run_options(p);
  p.flag("wall-clock", "keep the wall-clock budget (results then depend on the machine's load)");
  p.option("json", "FILE", "also write every run's counts and the totals to FILE (atomically)");
  p.flag("quiet", "no progress output");
  p.option("tables", "FILES",
           "run nothing: print the backend comparison of the comma-separated sweep documents "
           "FILES (as --json wrote them), one row each");
  if (!p.parse(argc, argv, first)) return 0;
  if (const auto files = p.maybe("tables")) {
    std::vector<nlohmann::json> docs;
    for (const std::string& file : parse_list(*files)) {
      try {
        docs.push_back(read_json_file(file));
      } catch (const std::exception& e) {
        throw UsageError(file + ": " + e.what());
      }
    }
    if (docs.empty()) throw UsageError("--tables: no file given");
    try {
      std::cout << sweep_comparison_markdown(docs);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--tables ") + *files + ": " + e.what());
    }
    return 0;
  }

  std::vector<int> seeds;
  try {
    seeds = parse_seed_list(p.get("seeds"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--seeds: ") + e.what());
  }
  std::vector<std::string> scenarios =
      p.has("scenarios") ? parse_list(p.get("scenarios")) : list_scenarios(scenario_directory());
  if (scenarios.empty()) throw UsageError("--scenarios: no scenario given");
  std::vector<std::string> overrides = run_option_overrides(p);
  if (!p.has("wall-clock")) overrides.insert(overrides.begin(), "solver.budget_mode=iterations");

  SweepProgress progress;
  if (!p.has("quiet")) {
    progress = [](int done, int total, const std::string& scenario, int seed,
                  const SweepCounts& c) {
      std::fprintf(stderr, "  [%3d/%d] %s seed %d: %d replans, %d infeasible, %d deadline misses\n",
                   done, total, scenario.c_str(), seed, c.replans, c.infeasible,
                   c.deadline_misses());
    };
  }
  const SweepResult result = run_sweep(scenarios, seeds, overrides, progress);

  const Scenario reference = commonroad::load_any_scenario(scenarios.front(), overrides);
  std::cout << "dtmpc sweep: " << scenarios.size() << " scenarios x " << seeds.size() << " seeds ("
            << p.get("seeds") << "), budget per replan "
            << budget_description(solve_options(reference.config)) << "\n\n"
            << sweep_table_markdown(scenarios, result.per_scenario, result.total);
  if (const auto out = p.maybe("json")) {
    write_file_atomically(*out, result.json.dump(1) + "\n");
    std::cout << "counts written to " << *out << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
