// dtmpc sensitivity — the DT-MPC vs conventional comparison of a scenario over a grid of
// configuration cells and noise seeds (the study and its spec: dtmpc/eval/sensitivity.h).
// Bad spec: exit code 2, nothing is run. Output in --out DIR, per scenario S: S.json (every
// run's numbers), S.md (the table), S.svg (the figure); each written atomically after each cell.

#include "dtmpc/eval/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "dtmpc/plot/format.h"

#include "args.h"
#include "commands.h"

namespace dtmpc::cli {
namespace {

std::string f2(double v) { return std::isfinite(v) ? plot::format_fixed(v, 2) : "—"; }

}  // namespace

int sensitivity_command(int argc, char** argv, int first) {
  ArgParser p("sensitivity",
              "Compare DT-MPC with the conventional planner on each scenario of SPEC over its\n"
              "configuration cells and noise seeds (docs/paper-fidelity.md): per cell the\n"
              "paired differences of max deceleration and min speed, as OUT/<scenario>.md\n"
              "(table), .svg (figure) and .json (every run). Runs one at a time; progress on\n"
              "stderr.");
  p.positional("SPEC", "study spec (JSON; see include/dtmpc/eval/sensitivity.h)", true);
  p.option("out", "DIR", "output directory (created)", "sensitivity");
  p.option("scenario", "NAME", "run only this scenario of the spec (e.g. one process per core)");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;
  const std::string spec_file = p.get("SPEC");
  SensitivitySpec spec;
  try {
    spec = read_sensitivity_spec(spec_file);
  } catch (const std::exception& e) {
    std::cerr << "dtmpc sensitivity: " << e.what() << "\n";
    return 2;
  }
  if (const auto only = p.maybe("scenario")) {
    if (std::find(spec.scenarios.begin(), spec.scenarios.end(), *only) == spec.scenarios.end()) {
      std::cerr << "dtmpc sensitivity: --scenario " << *only << " is not in " << spec_file << "\n";
      return 2;
    }
    spec.scenarios = {*only};
  }
  const std::string out_dir = p.get("out");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "dtmpc sensitivity: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  // Every configuration is loaded (and so checked) before the first run.
  try {
    check_sensitivity_spec(spec);
  } catch (const std::exception& e) {
    std::cerr << "dtmpc sensitivity: " << spec_file << ": " << e.what() << "\n";
    return 2;
  }
  SensitivityProgress progress;
  if (!p.has("quiet")) {
    progress.on_seed = [](int done, int total, const std::string& scenario,
                          const SensitivityCell& cell, int seed, const SensitivityOutcome& dt,
                          const SensitivityOutcome& conventional) {
      std::cerr << "[" << done << "/" << total << "] " << scenario << " " << cell.label << " seed "
                << seed << ": max decel DT " << f2(dt.max_decel_mps2) << ", conv. "
                << f2(conventional.max_decel_mps2) << " m/s²\n";
    };
    progress.on_written = [&out_dir](const std::string& scenario, int cells_done, int cells) {
      std::cerr << "wrote " << out_dir << "/" << scenario << ".{md,svg,json} (" << cells_done
                << " of " << cells << " cells)\n";
    };
  }
  run_sensitivity(spec, out_dir, "dtmpc sensitivity " + spec_file, progress);
  return 0;
}

}  // namespace dtmpc::cli
