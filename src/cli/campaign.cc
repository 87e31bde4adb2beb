// dtmpc campaign — risk audits at scale: many randomized closed-loop episodes
// of a campaign spec, run by local worker processes or as a Slurm job array,
// aggregated into DIR/summary.json and DIR/summary.md (docs/campaigns.md).

#include <filesystem>
#include <iostream>
#include <thread>

#include "dtmpc/campaign/executor.h"
#include "dtmpc/campaign/spec.h"
#include "dtmpc/campaign/store.h"
#include "dtmpc/campaign/summary.h"
#include "dtmpc/io/atomic_file.h"

#include "args.h"
#include "commands.h"

namespace dtmpc::cli {

namespace fs = std::filesystem;

namespace {

int print_status(const std::string& directory) {
  const CampaignStatus status = read_campaign_status(directory);
  int done = 0, total = 0, errors = 0;
  std::cout << "campaign " << status.name << " in " << directory << "\n";
  for (const CampaignStatus::Entry& e : status.entries) {
    std::cout << "  " << e.label << ": " << e.done << " / " << e.episodes << " episodes done";
    if (e.errors > 0) std::cout << " (" << e.errors << " with status error)";
    std::cout << "\n";
    done += e.done;
    total += e.episodes;
    errors += e.errors;
  }
  std::cout << (done == total ? "complete" : std::to_string(total - done) + " missing") << ": "
            << done << " / " << total << " episodes";
  if (errors > 0) std::cout << ", " << errors << " errors";
  std::cout << "\n";
  return 0;
}

int positive_int(const ArgParser& p, const std::string& name) {
  const int v = p.get_int(name);
  if (v < 1) throw UsageError("--" + name + " must be >= 1, got " + std::to_string(v));
  return v;
}

}  // namespace

int campaign_command(int argc, char** argv, int first) {
  ArgParser p("campaign",
              "Run the randomized closed-loop episodes of the campaign SPEC (scenarios, seeded\n"
              "factors, episode counts; docs/campaigns.md) and aggregate them into\n"
              "DIR/summary.json and DIR/summary.md. Each episode's record is written as it\n"
              "ends; running the same command again runs only the missing episodes.");
  p.positional("SPEC", "campaign spec .json (e.g. scenarios/campaigns/smoke.json)", false);
  p.option("out", "DIR", "output directory (default: campaigns/<name>)");
  p.option("jobs", "N", "local worker processes (default: the number of cores)");
  p.option("status", "DIR", "report which episodes of the campaign in DIR are done, and exit");
  p.flag("emit-slurm", "write DIR/campaign.sbatch (a Slurm job array) and exit");
  p.flag("slurm", "submit the episodes as a Slurm job array, wait, then summarize");
  p.option("chunk-size", "S", "episodes per Slurm array task", "8");
  p.option("partition", "NAME", "Slurm partition (--partition)");
  p.option("time", "LIMIT", "Slurm time limit per array task (--time, e.g. 01:00:00)");
  p.option("chunk", "I", "run the missing episodes of chunk I only (what an array task runs)");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;

  if (const auto dir = p.maybe("status")) return print_status(*dir);
  if (!p.has("SPEC")) throw UsageError("SPEC is required (or --status DIR)");
  if (p.has("slurm") && p.has("emit-slurm"))
    throw UsageError("--slurm and --emit-slurm exclude each other");
  const CampaignSpec spec = read_campaign_spec(p.get("SPEC"));
  const std::string directory = p.maybe("out").value_or("campaigns/" + spec.name);
  const CampaignStore store(directory, spec);
  std::ostream* progress = p.has("quiet") ? nullptr : &std::cerr;
  const int chunk_size = positive_int(p, "chunk-size");

  if (p.has("chunk")) {
    const int chunk = p.get_int("chunk");
    if (chunk < 0 || chunk >= chunk_count(spec, chunk_size)) {
      throw UsageError("--chunk must be in [0, " + std::to_string(chunk_count(spec, chunk_size)) +
                       ") for --chunk-size " + std::to_string(chunk_size));
    }
    const auto todo = store.missing(chunk_episodes(spec, chunk, chunk_size));
    const int jobs = p.has("jobs") ? positive_int(p, "jobs") : 1;
    std::cout << "dtmpc campaign " << spec.name << ": chunk " << chunk << ", " << todo.size()
              << " episodes to run\n";
    const LocalRunReport r = run_episodes_locally(spec, store, todo, jobs, progress);
    return r.crashed.empty() ? 0 : 1;
  }

  if (p.has("slurm") || p.has("emit-slurm")) {
    SlurmOptions o;
    o.chunk_size = chunk_size;
    o.partition = p.maybe("partition").value_or("");
    o.time_limit = p.maybe("time").value_or("");
    o.dtmpc_program = fs::read_symlink("/proc/self/exe").string();
    const std::string abs_dir = fs::absolute(directory).lexically_normal().string();
    fs::create_directories(fs::path(abs_dir) / "slurm");
    const std::string script = (fs::path(abs_dir) / "campaign.sbatch").string();
    write_file_atomically(
        script,
        sbatch_script(spec, fs::absolute(spec.file).lexically_normal().string(), abs_dir, o));
    std::cout << "dtmpc campaign " << spec.name << ": " << spec.total_episodes() << " episodes in "
              << chunk_count(spec, chunk_size) << " array tasks; sbatch script " << script << "\n";
    if (p.has("emit-slurm")) {
      std::cout << "submit with: sbatch " << script << "\n";
      return 0;
    }
    const int rc = submit_and_wait(script, progress);
    if (rc != 0) std::cerr << "dtmpc campaign: sbatch --wait exited with status " << rc << "\n";
  } else {
    const auto todo = store.missing(all_episodes(spec));
    const int jobs = p.has("jobs")
                         ? positive_int(p, "jobs")
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    std::cout << "dtmpc campaign " << spec.name << ": " << spec.total_episodes() << " episodes, "
              << spec.total_episodes() - static_cast<int>(todo.size()) << " done, " << todo.size()
              << " to run with " << jobs << " workers -> " << directory << "\n";
    run_episodes_locally(spec, store, todo, jobs, progress);
  }
  const nlohmann::json summary = write_campaign_summary(spec, store);
  std::cout << "\n"
            << summary_markdown(summary) << "\nsummary written to " << directory
            << "/summary.json and summary.md\n";
  int errors = 0;
  for (const auto& s : summary["scenarios"]) errors += s["errors"].get<int>();
  if (!summary["complete"].get<bool>()) {
    std::cerr << "dtmpc campaign: "
              << summary["episodes_total"].get<int>() - summary["episodes_done"].get<int>()
              << " episodes missing; run the same command again to resume\n";
    return 1;
  }
  if (errors > 0) {
    std::cerr << "dtmpc campaign: " << errors << " episodes ended with status error\n";
    return 1;
  }
  return 0;
}

}  // namespace dtmpc::cli
