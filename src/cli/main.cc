// dtmpc — the command-line front end of the decision-theoretic MPC library.

#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>

#include "dtmpc/core/version.h"
#include "dtmpc/solvers/backend_registry.h"

#include "allocator.h"
#include "args.h"
#include "build_info.h"
#include "commands.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**, int);
};

int version_command(int argc, char** argv, int first) {
  dtmpc::cli::ArgParser p(
      "version",
      "Print the dtmpc version, the solver libraries it was built with and the\n"
      "registered solver backends (solvers/backend_registry.h).");
  if (!p.parse(argc, argv, first)) return 0;
  std::cout << "dtmpc " << dtmpc::kVersion << "\n"
            << dtmpc::cli::program_build_info() << "solver backends:\n";
  for (const dtmpc::BackendInfo& b : dtmpc::solver_backends()) {
    std::cout << "  " << b.name << ": " << b.description
              << (b.available ? "" : " (not available: " + b.unavailable_reason + ")") << "\n";
  }
  return 0;
}

constexpr Command kCommands[] = {
    {"run", "closed-loop simulation of a scenario (default: phantom_cleared)",
     dtmpc::cli::run_command},
    {"import-commonroad", "convert a CommonRoad scenario (.xml) into a dtmpc scenario file",
     dtmpc::cli::import_commonroad_command},
    {"compare", "compare solver backends on a scenario", dtmpc::cli::compare_command},
    {"bench", "replanning-time benchmark (paper Table II and scaling rows)",
     dtmpc::cli::bench_command},
    {"campaign", "risk audit: many randomized episodes, locally or on Slurm",
     dtmpc::cli::campaign_command},
    {"commonroad-benchmark", "CommonRoad scenarios in closed loop, judged as CommonRoad judges",
     dtmpc::cli::commonroad_benchmark_command},
    {"report", "regenerate docs/results.md and its figures", dtmpc::cli::report_command},
    {"sweep", "scenarios over many noise seeds: failed replans by cause",
     dtmpc::cli::sweep_command},
    {"sensitivity", "DT-MPC vs conventional over configuration cells and seeds",
     dtmpc::cli::sensitivity_command},
    {"serve", "browser dashboard (cpp-httplib)", dtmpc::cli::serve_command},
    {"node", "Cyclone DDS node speaking ROS 2 wire conventions", dtmpc::cli::node_command},
    {"sim", "closed-loop simulation with the plans of a node over DDS (--dds)",
     dtmpc::cli::sim_command},
    {"version", "print version and build information", version_command},
};

void print_help() {
  std::cout << "usage: dtmpc <command> [options]\n\n"
               "Decision-theoretic MPC: motion planning with weighted maneuver preferences\n"
               "under uncertainty (Tas, Brusius, Stiller).\n\ncommands:\n";
  for (const Command& c : kCommands) {
    const std::size_t width = std::max<std::size_t>(10, std::strlen(c.name) + 2);
    std::cout << "  " << c.name << std::string(width - std::strlen(c.name), ' ') << c.summary
              << "\n";
  }
  std::cout << "\nRun 'dtmpc <command> --help' for the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  dtmpc::cli::tune_allocator_for_repeated_solves();
  if (argc < 2) {
    print_help();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help();
    return 0;
  }
  if (name == "--version") return version_command(argc, argv, 2);
  for (const Command& c : kCommands) {
    if (name == c.name) {
      try {
        return c.run(argc, argv, 2);
      } catch (const dtmpc::cli::UsageError& e) {
        std::cerr << "dtmpc " << name << ": " << e.what() << "\n";
        return 2;
      } catch (const std::exception& e) {
        std::cerr << "dtmpc " << name << ": error: " << e.what() << "\n";
        return 2;
      }
    }
  }
  std::cerr << "dtmpc: unknown command '" << name << "' (see dtmpc --help)\n";
  return 2;
}
