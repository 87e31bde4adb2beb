#pragma once
// `dtmpc commonroad-benchmark PATH...` (docs/commonroad.md): every CommonRoad
// scenario file of the given files and folders imported, run in closed loop
// with the iterations budget (the verdicts do not depend on the machine's
// load) and judged as CommonRoad judges a solution (commonroad/judge.h).
//
// Output directory, the only state a benchmark has (as a campaign's):
//   DIR/benchmark.json              the normalized run (files, options); a
//                                   directory of another run is refused
//   DIR/scenarios/<name>.json       one record per finished scenario
//   DIR/solutions/<name>.xml        the CommonRoad solution (KS, vehicle
//                                   type 1) of every solved scenario
//   DIR/summary.json, summary.md    the aggregate
// Every file is written atomically; a run killed at any point resumes by
// running exactly the scenarios without a record. Each scenario runs in its
// own worker process (campaign/worker_pool.h) with a time limit: a crash or
// a hang becomes that scenario's record (status "crashed" / "timeout"),
// never the benchmark's end. Slurm: chunks of the scenario list as array
// tasks, each running `commonroad-benchmark --resume DIR --chunk i`.
//
// A scenario's record: "name", "file", "status" (solved | failed | refused |
// crashed | timeout), "category" (one of kCategories), "reason", and, when
// imported, the judge's verdicts (collision_free with the obstacle and
// whether from behind, goal_reached, ks_feasible, on_road, their notes), the
// minimum gap to an obstacle, the maximum deceleration, solve-time median
// and maximum, replans and solver failures.
//
// Categories, the first that applies: refused (the import refused the file,
// e.g. a map without a planning problem), crashed, timeout, rear-ended (the
// first overlap is with an obstacle behind the ego's centre), hit ahead
// (any other overlap), left the road, infeasible (not KS-feasible), stopped
// short of the goal (the ego ended before the goal along its route), missed
// the goal (passed it, or outside its time, speed or heading), solved.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dtmpc {

/// The failure categories (and "solved"), in the order the summary lists them.
extern const std::vector<std::string> kBenchmarkCategories;

struct BenchmarkScenario {
  std::string name;  ///< unique in the run: the file stem (a suffix "~2" ... on a clash)
  std::string file;  ///< absolute, normalized
};

struct BenchmarkConfig {
  std::vector<BenchmarkScenario> scenarios;
  std::string planner = "dt";          ///< loop.planner: "dt" or "conventional"
  std::vector<std::string> overrides;  ///< --set KEY=VALUE for every scenario
  double timeout_s = 900.0;            ///< per scenario (the worker is killed after it)

  nlohmann::json to_json() const;
  static BenchmarkConfig from_json(const nlohmann::json& j, const std::string& label);
};

/// The scenario files of `paths`: a file as it is, a folder's regular *.xml
/// files (not recursive), each folder's in name order; duplicates (the same
/// file twice) once. Throws std::runtime_error for a path that does not
/// exist or is neither, and for a folder without .xml files.
std::vector<BenchmarkScenario> benchmark_scenarios(const std::vector<std::string>& paths);

/// Runs one scenario in this process and returns its record; writes its
/// solution into `solution_file` when it is solved and the name is not
/// empty. An import refusal or an exception during the run is a record
/// (refused / crashed), never a throw.
nlohmann::json run_benchmark_scenario(const BenchmarkScenario& scenario,
                                      const BenchmarkConfig& config,
                                      const std::string& solution_file);

/// The aggregate of `records` (in scenario order): "scenarios",
/// "with_planning_problem", "imported", "import_rate", "solved",
/// "solve_rate" (solved / with_planning_problem), "crashes", "timeouts",
/// "by_category" {category: count}, "planner", and "rows" (one per
/// scenario: name, category, and the figures of the table).
nlohmann::json benchmark_summary(const BenchmarkConfig& config,
                                 const std::vector<nlohmann::json>& records);
/// summary.md: the totals, the categories and one row per scenario.
std::string benchmark_summary_md(const nlohmann::json& summary);

class BenchmarkStore {
 public:
  /// Opens `directory` for `config`: creates it (and benchmark.json) if new;
  /// throws std::runtime_error if it records another benchmark.
  BenchmarkStore(std::string directory, const BenchmarkConfig& config);
  /// Opens an existing benchmark directory (its benchmark.json).
  static BenchmarkConfig read_config(const std::string& directory);

  const std::string& directory() const { return directory_; }
  std::string record_path(const BenchmarkScenario& s) const;
  std::string solution_path(const BenchmarkScenario& s) const;
  bool done(const BenchmarkScenario& s) const;
  nlohmann::json read(const BenchmarkScenario& s) const;
  void write(const BenchmarkScenario& s, const nlohmann::json& record) const;

 private:
  std::string directory_;
};

struct BenchmarkRunOptions {
  int jobs = 1;
  /// Only chunk `chunk` of size `chunk_size` of the scenario list (Slurm
  /// array tasks); unset = all.
  std::optional<int> chunk;
  int chunk_size = 4;
  std::ostream* progress = nullptr;
};

/// Runs the missing scenarios of `config` into `store` in worker processes
/// and, unless a chunk is chosen, writes summary.json and summary.md from all
/// records present; returns the summary (the records present when a chunk ran).
nlohmann::json run_benchmark(const BenchmarkConfig& config, const BenchmarkStore& store,
                             const BenchmarkRunOptions& options);

}  // namespace dtmpc
