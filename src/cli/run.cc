// dtmpc run — closed-loop simulation of one scenario with a JSON log.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "dtmpc/commonroad/run_judge.h"
#include "dtmpc/commonroad/solution.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/replay.h"

#include "args.h"
#include "commands.h"
#include "run_options.h"

namespace dtmpc::cli {
namespace {

/// `dtmpc run --replay LOG`: the log's run again, its plans compared with the log's.
int replay_command(const ArgParser& p, const std::string& file) {
  for (const char* o : {"SCENARIO", "planner", "model", "sim-model", "solver",
                        "commonroad-solution", "planning-problem", "default-speed-limit"}) {
    if (p.maybe(o)) {
      throw UsageError(std::string("--replay takes the scenario and its configuration from the "
                                   "log: ") +
                       (o == std::string("SCENARIO") ? "SCENARIO" : "--" + std::string(o)) +
                       " cannot be given with it");
    }
  }
  if (!p.all("set").empty() || p.has("deterministic")) {
    throw UsageError(
        "--replay takes the configuration from the log: --set and --deterministic "
        "cannot be given with it");
  }
  const nlohmann::json log = read_run_log(file);
  const ReplayedRun replayed = replay_run_log(log, file);
  const RunResult& run = replayed.run;
  const RunConfig& config = run.config;
  std::cout << "dtmpc run --replay " << file << ": " << run.scenario << " (" << log["steps"].size()
            << " replans, " << run.edits.size() << " edits)\n"
            << "  budget per replan: " << budget_description(solve_options(config)) << "\n";
  bool wall_clock = !config.solver.deterministic();
  for (const AppliedEdit& e : run.edits) wall_clock |= !e.scenario->config.solver.deterministic();
  if (wall_clock) {
    std::cout << "  note: the run used the wall-clock budget, so its solves' iterations depended "
                 "on the machine: the replay need not reproduce its plans (the iterations budget, "
                 "solver.budget_mode=iterations, does)\n";
  }
  print_summary(std::cout, run.summary);
  if (const auto out = p.maybe("out")) {
    write_file_atomically(*out, run_log_text(*replayed.scenario, run));
    std::cout << "log of the replay written to " << *out << "\n";
  }
  // Compare the replan records (timing fields aside) and the edits.
  const nlohmann::json& logged = log["steps"];
  std::string difference;
  if (logged.size() != run.steps.size()) {
    difference = "the log has " + std::to_string(logged.size()) + " replans, the replay " +
                 std::to_string(run.steps.size());
  }
  for (size_t i = 0; difference.empty() && i < run.steps.size(); ++i) {
    const std::string d = replan_record_difference(logged[i], step_to_json(run, int(i)));
    if (!d.empty()) difference = "replan " + std::to_string(i) + ": " + d;
  }
  const size_t logged_edits = log.value("edits", nlohmann::json::array()).size();
  if (difference.empty() && logged_edits != run.edits.size()) {
    difference = "the log has " + std::to_string(logged_edits) + " edits, the replay applied " +
                 std::to_string(run.edits.size());
  }
  if (!difference.empty()) {
    std::cout << "replay DIFFERS from the log: " << difference << "\n";
    return 1;
  }
  std::cout << "replay reproduces the log: " << run.steps.size()
            << " replan records identical apart from their timing fields\n";
  return 0;
}

}  // namespace

int run_command(int argc, char** argv, int first) {
  ArgParser p("run",
              "Simulate SCENARIO in closed loop (perception noise, scripted agents, the planner\n"
              "replanning every k steps) and print a summary; --out writes the full JSON log.\n"
              "Without SCENARIO the built-in default phantom_cleared runs.");
  p.positional("SCENARIO",
               "scenario name (see scenarios/), path to a scenario .json file, or a CommonRoad "
               "scenario .xml (imported as by import-commonroad)",
               false);
  add_run_options(p);
  add_commonroad_options(p);
  p.option("out", "FILE.json",
           "write the JSON log (steps, trajectory, summary) atomically to FILE");
  p.option("commonroad-solution", "OUT.xml",
           "CommonRoad scenario: write the executed trajectory atomically as a CommonRoad "
           "solution file (vehicle type 1, the model of --vehicle-model)");
  p.option("vehicle-model", "KS|ST",
           "vehicle model of the CommonRoad solution: KS (kinematic single track, what the "
           "CommonRoad judge checks) or ST (single track)",
           "KS");
  p.option("cost-function", "ID",
           "cost function id of the CommonRoad solution's benchmark id (JB1, SA1, WX1, SM1, "
           "SM2, SM3, MW1, TR1)",
           "SM1");
  p.flag("quiet", "no progress output");
  p.option("replay", "LOG.json",
           "run the run of a log (`--out`, or a dashboard run's log with its edits) again from "
           "its scenario document and edits, and compare the replan records with the log's "
           "(timing fields aside): exit status 1 when they differ. Exact in the iterations "
           "budget mode. --out writes the replay's log");
  p.flag("deterministic",
         "measure each replan's budget in solver iterations instead of wall-clock time (the "
         "same as --set solver.budget_mode=iterations): the run then gives the same result on "
         "any machine and under any load");
  if (!p.parse(argc, argv, first)) return 0;
  if (const auto log = p.maybe("replay")) return replay_command(p, *log);

  Scenario scenario = load_configured_scenario(p, "phantom_cleared");
  if (p.has("deterministic")) scenario.config.solver.budget_mode = BudgetMode::kIterations;
  const auto solution_file = p.maybe("commonroad-solution");
  if (solution_file && !scenario.commonroad) {
    throw UsageError("--commonroad-solution needs a CommonRoad scenario (.xml or imported)");
  }
  if (solution_file) {  // checked before the run, not after it
    const std::string cost = p.get("cost-function");
    if (std::find(commonroad::kCostFunctions.begin(), commonroad::kCostFunctions.end(), cost) ==
        commonroad::kCostFunctions.end()) {
      throw UsageError("--cost-function: unknown CommonRoad cost function '" + cost + "'");
    }
    const std::string model = p.get("vehicle-model");
    if (model != "KS" && model != "ST") {
      throw UsageError("--vehicle-model must be KS or ST, got '" + model + "'");
    }
    if (std::abs(scenario.config.ocp.sample_time_s - scenario.commonroad->time_step_s) > 1e-9) {
      throw UsageError("--commonroad-solution needs the CommonRoad time step as sample time (" +
                       std::to_string(scenario.commonroad->time_step_s) + " s)");
    }
  }
  const bool quiet = p.has("quiet");
  std::cout << "dtmpc run: " << scenario.name << " (" << to_string(scenario.config.loop.planner)
            << " planner, " << to_string(scenario.config.loop.planner_model) << " model, "
            << scenario.config.loop.solver << ", " << scenario.config.loop.duration_s << " s"
            << (scenario.goal ? ", ends at the goal region" : "") << ")\n"
            << "  budget per replan: " << budget_description(solve_options(scenario.config))
            << "\n";
  double next_report = 1.0;
  RunResult run = run_closed_loop(scenario, [&](double t, double duration) {
    if (quiet || t + 1e-9 < next_report) return;
    std::fprintf(stderr, "  t = %4.1f / %.1f s\n", t, duration);
    next_report = std::floor(t) + 1.0;
  });
  commonroad::judge_commonroad(scenario, &run);
  print_summary(std::cout, run.summary);
  if (solution_file) {
    const commonroad::Solution solution =
        commonroad::make_solution(scenario, run, p.get("cost-function"), p.get("vehicle-model"));
    write_file_atomically(*solution_file, commonroad::solution_xml(solution));
    std::cout << "CommonRoad solution " << solution.benchmark_id << " (" << solution.states.size()
              << " states) written to " << *solution_file << "\n";
  }
  if (const auto out = p.maybe("out")) {
    write_file_atomically(*out, run_log_text(scenario, run));
    std::cout << "log written to " << *out << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
