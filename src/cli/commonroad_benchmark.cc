// dtmpc commonroad-benchmark — every CommonRoad scenario of the given files
// and folders in closed loop, judged as CommonRoad judges a solution
// (eval/commonroad_benchmark.h, docs/commonroad.md). Parses, runs the library
// and prints.

#include "dtmpc/eval/commonroad_benchmark.h"

#include <filesystem>
#include <iostream>

#include "dtmpc/campaign/executor.h"
#include "dtmpc/io/atomic_file.h"

#include "args.h"
#include "commands.h"

namespace dtmpc::cli {

namespace fs = std::filesystem;

namespace {

int positive(const ArgParser& p, const std::string& name) {
  const int v = p.get_int(name);
  if (v < 1) throw UsageError("--" + name + " must be >= 1, got " + std::to_string(v));
  return v;
}

}  // namespace

int commonroad_benchmark_command(int argc, char** argv, int first) {
  ArgParser p("commonroad-benchmark",
              "Run every CommonRoad scenario (.xml, formats 2018b and 2020a) of the given files\n"
              "and folders in closed loop (the iterations budget) and judge it as CommonRoad\n"
              "judges a solution: collision-free (occupancies), goal reached, KS-feasible\n"
              "(Ford Escort), on the road. Writes DIR/scenarios/<name>.json per scenario,\n"
              "DIR/solutions/<name>.xml per solved one, DIR/summary.json and summary.md.\n"
              "Running the same command again runs only the scenarios without a record.");
  p.positionals("PATH", "CommonRoad scenario files (.xml) and folders of them", false);
  p.option("out", "DIR", "output directory", "commonroad-benchmark");
  p.option("jobs", "N", "worker processes", "1");
  p.option("planner", "dt|conventional", "the planner of every run", "dt");
  p.repeated("set", "KEY=VALUE", "configuration override for every scenario (as dtmpc run)");
  p.option("timeout", "S", "a scenario still running after S seconds is a timeout", "900");
  p.option("resume", "DIR", "continue the benchmark recorded in DIR (its files and options)");
  p.option("chunk", "I", "run the missing scenarios of chunk I only (what a Slurm task runs)");
  p.option("chunk-size", "S", "scenarios per chunk (Slurm array task)", "4");
  p.flag("emit-slurm", "write DIR/benchmark.sbatch (a Slurm job array) and exit");
  p.flag("slurm", "submit the scenarios as a Slurm job array, wait, then summarize");
  p.option("partition", "NAME", "Slurm partition (--partition)");
  p.option("time", "LIMIT", "Slurm time limit per array task (--time)");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;

  BenchmarkConfig config;
  std::string directory;
  if (const auto dir = p.maybe("resume")) {
    directory = *dir;
    config = BenchmarkStore::read_config(directory);
  } else {
    if (!p.has("PATH")) throw UsageError("PATH is required (or --resume DIR)");
    config.scenarios = benchmark_scenarios(p.all("PATH"));
    config.planner = p.get("planner");
    if (config.planner != "dt" && config.planner != "conventional") {
      throw UsageError("--planner must be dt or conventional, got '" + config.planner + "'");
    }
    config.overrides = p.all("set");
    config.timeout_s = p.get_double("timeout");
    if (!(config.timeout_s > 0.0)) throw UsageError("--timeout must be > 0");
    directory = p.get("out");
  }
  const BenchmarkStore store(directory, config);
  BenchmarkRunOptions options;
  options.jobs = positive(p, "jobs");
  options.chunk_size = positive(p, "chunk-size");
  options.progress = p.has("quiet") ? nullptr : &std::cerr;
  const int chunks =
      (static_cast<int>(config.scenarios.size()) + options.chunk_size - 1) / options.chunk_size;
  if (p.has("chunk")) {
    const int chunk = p.get_int("chunk");
    if (chunk < 0 || chunk >= chunks) {
      throw UsageError("--chunk must be in [0, " + std::to_string(chunks) + ")");
    }
    options.chunk = chunk;
    run_benchmark(config, store, options);
    return 0;
  }
  if (p.has("slurm") || p.has("emit-slurm")) {
    SlurmOptions o;
    o.chunk_size = options.chunk_size;
    o.partition = p.maybe("partition").value_or("");
    o.time_limit = p.maybe("time").value_or("");
    o.dtmpc_program = fs::read_symlink("/proc/self/exe").string();
    const std::string abs_dir = fs::absolute(directory).lexically_normal().string();
    fs::create_directories(fs::path(abs_dir) / "slurm");
    const std::string script = (fs::path(abs_dir) / "benchmark.sbatch").string();
    const std::string command = shell_quoted(o.dtmpc_program) + " commonroad-benchmark --resume " +
                                shell_quoted(abs_dir) +
                                " --chunk \"$SLURM_ARRAY_TASK_ID\" --chunk-size " +
                                std::to_string(o.chunk_size) + " --jobs 1";
    const std::string description =
        "dtmpc commonroad-benchmark: " + std::to_string(config.scenarios.size()) +
        " scenarios in " + std::to_string(chunks) + " array tasks of up to " +
        std::to_string(o.chunk_size) +
        ".\n# A task runs only the missing scenarios of its "
        "chunk, so resubmitting resumes.";
    write_file_atomically(script, sbatch_array_script("dtmpc-commonroad-benchmark", description,
                                                      chunks, abs_dir, o, command));
    std::cout << "dtmpc commonroad-benchmark: " << config.scenarios.size() << " scenarios in "
              << chunks << " array tasks; sbatch script " << script << "\n";
    if (p.has("emit-slurm")) {
      std::cout << "submit with: sbatch " << script << "\n";
      return 0;
    }
    const int rc = submit_and_wait(script, options.progress);
    if (rc != 0)
      std::cerr << "dtmpc commonroad-benchmark: sbatch --wait exited with " << rc << "\n";
    options.jobs = 1;  // summarize (whatever the tasks left missing runs here)
  }
  std::cout << "dtmpc commonroad-benchmark: " << config.scenarios.size() << " scenarios, planner "
            << config.planner << ", " << options.jobs << " worker" << (options.jobs == 1 ? "" : "s")
            << " -> " << directory << "\n";
  const nlohmann::json summary = run_benchmark(config, store, options);
  std::cout << "\n"
            << benchmark_summary_md(summary) << "\nsummary written to " << directory
            << "/summary.json and summary.md\n";
  return summary.value("crashes", 0) + summary.value("timeouts", 0) > 0 ? 1 : 0;
}

}  // namespace dtmpc::cli
