// dtmpc compare: command line -> CompareRequest (compare_request.h).

#include "compare_request.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <sstream>

#include "dtmpc/solvers/backend_registry.h"

#include "run_options.h"

namespace dtmpc::cli {
namespace {

/// Single-instance horizons: the paper's N = 60 with half and twice it, so
/// that the tables show how each method grows with the problem size.
constexpr const char* kDefaultHorizons = "30,60,120";

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::vector<std::string> available_backend_names() {
  std::vector<std::string> names;
  for (const BackendInfo& b : solver_backends()) {
    if (b.available) names.push_back(b.name);
  }
  return names;
}

std::vector<std::string> read_backends(const ArgParser& p) {
  const std::vector<std::string> backends = split(p.get("backends"));
  if (backends.empty()) throw UsageError("--backends is empty");
  for (const std::string& b : backends) {
    const BackendInfo* info = find_solver_backend(b);
    if (info == nullptr) {
      throw UsageError("unknown backend '" + b +
                       "' (expected one of: " + join(solver_backend_names(), ", ") + ")");
    }
    if (!info->available) {
      throw UsageError("backend '" + b + "' is not available: " + info->unavailable_reason);
    }
  }
  return backends;
}

/// --horizons, or the defaults plus the scenario's own N; ascending, distinct.
std::vector<int> read_horizons(const ArgParser& p, const OcpOptions& ocp) {
  std::vector<int> horizons;
  for (const std::string& s : split(p.maybe("horizons").value_or(kDefaultHorizons))) {
    size_t used = 0;
    int N = 0;
    try {
      N = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || N < 1) {
      throw UsageError("--horizons expects positive integers, got '" + s + "'");
    }
    if (std::find(horizons.begin(), horizons.end(), N) == horizons.end()) horizons.push_back(N);
  }
  if (horizons.empty()) throw UsageError("--horizons is empty");
  if (!p.has("horizons") &&
      std::find(horizons.begin(), horizons.end(), ocp.num_steps) == horizons.end()) {
    horizons.push_back(ocp.num_steps);
  }
  std::sort(horizons.begin(), horizons.end());
  for (int N : horizons) {
    OcpOptions o = ocp;
    o.num_steps = N;
    std::string error;
    if (!o.IsValid(&error)) throw UsageError("--horizons " + std::to_string(N) + ": " + error);
  }
  return horizons;
}

}  // namespace

void add_compare_options(ArgParser& p) {
  p.positional("SCENARIO", "scenario name (see scenarios/) or path to a scenario .json file",
               false);
  add_run_options(p);
  p.option("backends", "LIST",
           "comma-separated backends (registered: " + join(solver_backend_names(), ", ") + ")",
           join(available_backend_names(), ","));
  p.option("json", "FILE", "write the results as JSON (atomically)");
  p.option("duration", "SECONDS", "closed-loop duration (default: the scenario's)");
  p.option("instance-budget", "SECONDS", "time budget of the single-instance solves", "10");
  p.option("horizons", "LIST",
           "horizon lengths N of the single-instance solves (default: 30,60,120 and the "
           "scenario's N: the growth of each method with the problem size)");
  p.option("tolerance", "VALUE",
           "violation above which an accepted plan makes a run unsafe (default: "
           "solver.constraint_tolerance)");
  p.flag("no-closed-loop", "only the single-instance solves");
}

CompareRequest read_compare_request(const ArgParser& p, int argc, char** argv) {
  if (p.has("solver")) throw UsageError("compare selects backends with --backends, not --solver");
  CompareRequest r;
  r.scenario = load_configured_scenario(p, "phantom_cleared");
  r.backends = read_backends(p);
  if (p.has("duration")) {
    const double d = p.get_double("duration");
    if (!(d > 0.0)) throw UsageError("--duration must be > 0");
    r.scenario.config.loop.duration_s = d;
  }
  r.instance_budget_s = p.get_double("instance-budget");
  if (!(r.instance_budget_s > 0.0)) throw UsageError("--instance-budget must be > 0");
  r.horizons = read_horizons(p, r.scenario.config.ocp);
  r.tolerance = p.has("tolerance") ? p.get_double("tolerance")
                                   : r.scenario.config.solver.constraint_tolerance;
  if (!(r.tolerance > 0.0)) throw UsageError("--tolerance must be > 0");
  r.closed_loop = !p.has("no-closed-loop");
  r.json_path = p.maybe("json");
  if (r.json_path) {
    const std::filesystem::path dir = std::filesystem::absolute(*r.json_path).parent_path();
    if (!std::filesystem::is_directory(dir)) {
      throw UsageError("--json " + *r.json_path + ": directory " + dir.string() +
                       " does not exist");
    }
  }
  for (int i = 0; i < argc; ++i) r.command_line += (i ? " " : "") + std::string(argv[i]);
  return r;
}

}  // namespace dtmpc::cli
