// dtmpc import-commonroad — a CommonRoad scenario file as a dtmpc scenario
// document (commonroad/import.h; the mapping is in docs/commonroad.md).

#include <iostream>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "args.h"
#include "commands.h"
#include "run_options.h"

namespace dtmpc::cli {

int import_commonroad_command(int argc, char** argv, int first) {
  ArgParser p("import-commonroad",
              "Convert a CommonRoad scenario (XML, format 2018b or 2020a) into a dtmpc scenario\n"
              "file:"
              " the ego route along the lanelets from the planning problem's initial state\n"
              "to its goal, obstacles as agents replaying their recorded trajectories, the goal\n"
              "region, speed limits from traffic signs. What dtmpc does not use is named in a\n"
              "warning with its XML line; what would change the problem is an error.");
  p.positional("FILE", "CommonRoad scenario file (.xml)", true);
  add_commonroad_options(p);
  p.option("out", "FILE.json",
           "write the scenario atomically to FILE (default: print it on standard output)");
  p.flag("strict", "treat every warning as an error (exit code 2)");
  if (!p.parse(argc, argv, first)) return 0;

  const std::string file = p.get("FILE");
  const commonroad::ImportResult imported =
      commonroad::import_commonroad(file, commonroad_import_options(p));
  for (const std::string& w : imported.warnings) std::cerr << "warning: " << w << "\n";
  if (p.has("strict") && !imported.warnings.empty()) {
    std::cerr << "dtmpc import-commonroad: " << imported.warnings.size()
              << " warning(s) with --strict: nothing written\n";
    return 2;
  }
  // The document must load as it will be loaded: checked before it is
  // written, so a file written is a file that loads.
  const Scenario scenario =
      scenario_from_json(imported.scenario, builtin_defaults(), file, kBuiltInDefaults);
  const std::string text = imported.scenario.dump(1) + "\n";
  if (const auto out = p.maybe("out")) {
    write_file_atomically(*out, text);
    std::cerr << "scenario " << scenario.name << " (" << scenario.agents.size() << " agents, "
              << scenario.routes.size() << " routes, " << imported.warnings.size()
              << " warnings) written to " << *out << "\n";
  } else {
    std::cout << text;
  }
  return 0;
}

}  // namespace dtmpc::cli
