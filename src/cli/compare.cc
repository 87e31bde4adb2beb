// dtmpc compare — the solver backends on one scenario (dtmpc/eval/compare.h): read the command
// line (compare_request.h), run the comparison, print its Markdown tables and write its JSON
// record.

#include "dtmpc/eval/compare.h"

#include <iostream>

#include "dtmpc/eval/compare_json.h"
#include "dtmpc/eval/compare_tables.h"
#include "dtmpc/io/atomic_file.h"

#include "args.h"
#include "build_info.h"
#include "commands.h"
#include "compare_request.h"

namespace dtmpc::cli {

int compare_command(int argc, char** argv, int first) {
  ArgParser p("compare",
              "Solve SCENARIO with each solver backend: the first replan as a single instance\n"
              "(the same OcpProblem and initial guess for every backend, with a generous time\n"
              "budget, also for each --horizons N) and a closed-loop run with the configured\n"
              "budget. Costs, violations, chance margins and clearances come from the shared\n"
              "evaluator (evaluate_plan), never from a backend's own report. A run is safe when\n"
              "it has no collision and every accepted plan violates no constraint by more than\n"
              "--tolerance.");
  add_compare_options(p);
  if (!p.parse(argc, argv, first)) return 0;
  const CompareRequest request = read_compare_request(p, argc, argv);

  const RunConfig& cfg = request.scenario.config;
  std::cout << "dtmpc compare: " << request.scenario.name << " (" << to_string(cfg.loop.planner)
            << " planner, " << to_string(cfg.loop.planner_model) << " model; closed loop "
            << cfg.loop.duration_s << " s at a " << cfg.solver.time_budget_s * 1e3
            << " ms budget; instances at " << request.instance_budget_s << " s)\n";
  const CompareResults results = run_comparison(request);
  std::cout << compare_tables_markdown(request, results);

  if (request.json_path) {
    write_file_atomically(*request.json_path,
                          compare_to_json(request, results, program_build_info()).dump(1) + "\n");
    std::cout << "\nresults written to " << *request.json_path << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
