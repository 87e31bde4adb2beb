// Subcommands whose issues have not landed yet. Each parses its own --help so
// the command skeleton is complete, and otherwise reports that it is not
// available in this build (exit code 3) instead of pretending to work.

#include <iostream>

#include "args.h"
#include "commands.h"

namespace dtmpc::cli {
namespace {

int not_available(const char* name, const char* summary, int argc, char** argv, int first) {
  ArgParser p(name, summary);
  if (!p.parse(argc, argv, first)) return 0;
  std::cerr << "dtmpc " << name << ": not available in this build yet\n";
  return 3;
}

}  // namespace

int serve_command(int argc, char** argv, int first) {
  return not_available("serve",
                       "Serve the browser dashboard (trajectories, chance-constraint margins, "
                       "maneuver weights, live scenario editing) on 127.0.0.1.",
                       argc, argv, first);
}

}  // namespace dtmpc::cli
