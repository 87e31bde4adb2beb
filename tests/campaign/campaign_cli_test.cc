// dtmpc campaign end to end with local worker processes: the summary, resume
// after lost records and after killing the campaign, --status, refusing a
// directory of another campaign, spec errors, and the Slurm chunk command.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace dtmpc::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kDtmpc = DTMPC_BINARY;

/// Two scenarios, `episodes` short episodes each.
json tiny_spec(int episodes) {
  return {{"name", "tiny"},
          {"seed", 11},
          {"episodes", episodes},
          {"set", {{"/duration_s", 1.0}, {"/config/solver/time_budget_s", 2.0}}},
          {"factors",
           {{{"path", "/config/sensor/seed"}, {"seed", true}},
            {{"path", "/ego/speed_mps"}, {"uniform", {8.0, 10.0}}}}},
          {"scenarios",
           {{{"scenario", "phantom_cleared"}},
            {{"scenario", "phantom_persistent"}, {"label", "persistent"}}}}};
}

class CampaignCli : public TempDirTest {
 protected:
  std::string write_spec(const json& spec, const std::string& name = "spec.json") {
    const fs::path file = dir_ / name;
    std::ofstream(file) << spec.dump(1);
    return file.string();
  }
  CommandResult campaign(const std::string& args) {
    return run_command(kDtmpc + " campaign " + args);
  }
};

TEST_F(CampaignCli, RunsSummarizesAndResumesOnlyMissingEpisodes) {
  const std::string spec = write_spec(tiny_spec(3));
  const fs::path out = dir_ / "out";
  CommandResult r = campaign(spec + " --out " + out.string() + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("6 to run with 2 workers"), std::string::npos) << r.output;
  const json summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["complete"].get<bool>());
  ASSERT_EQ(summary["scenarios"].size(), 2u);
  for (const json& s : summary["scenarios"]) {
    EXPECT_EQ(s["episodes"], 3);
    EXPECT_EQ(s["completed"], 3);
    EXPECT_EQ(s["errors"], 0);
    EXPECT_TRUE(s["collisions"]["real"].contains("ego_at_fault"));
    EXPECT_TRUE(s["collisions"]["phantom"].contains("not_at_fault"));
    EXPECT_GT(s["stop_checks"].get<int>(), 0) << s.dump();  // the phantom is followed
    const double lo = s["violation_ci95"][0], hi = s["violation_ci95"][1];
    EXPECT_LE(lo, hi);
    EXPECT_EQ(s["alpha"], 0.05);
    EXPECT_GT(s["solve_ms"]["count"].get<int>(), 0);
    EXPECT_GT(s["ticks"].get<int>(), 0);
  }
  const std::string table = outcome_table(out / "summary.md");
  EXPECT_NE(table.find("| persistent | 3 |"), std::string::npos) << table;

  // Lose one record (as a killed worker would): only that episode runs again,
  // and the outcome table is the same.
  fs::remove(out / "episodes" / "persistent" / "000001.json");
  r = campaign(spec + " --out " + out.string() + " --status " + out.string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("persistent: 2 / 3 episodes done"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 missing"), std::string::npos) << r.output;
  r = campaign(spec + " --out " + out.string() + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("5 done, 1 to run"), std::string::npos) << r.output;
  EXPECT_EQ(outcome_table(out / "summary.md"), table);

  // A complete campaign runs nothing.
  r = campaign(spec + " --out " + out.string() + " --quiet");
  EXPECT_NE(r.output.find("6 done, 0 to run"), std::string::npos) << r.output;

  // Another campaign in the same directory is refused, and nothing is lost.
  json other = tiny_spec(3);
  other["seed"] = 12;
  r = campaign(write_spec(other, "other.json") + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("holds another campaign"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "episodes" / "persistent" / "000001.json"));
}

TEST_F(CampaignCli, AKilledCampaignResumesWithTheSameCommand) {
  const std::string spec = write_spec(tiny_spec(3));
  const fs::path out = dir_ / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string o = out.string();
    execl(kDtmpc.c_str(), kDtmpc.c_str(), "campaign", spec.c_str(), "--out", o.c_str(), "--jobs",
          "1", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once the first record is on disk.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out / "episodes" / "phantom_cleared" / "000000.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the worker dies with it
  CommandResult r = campaign("--status " + out.string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
  r = campaign(spec + " --out " + out.string() + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find(" 0 to run"), std::string::npos) << r.output;
  EXPECT_TRUE(read_json(out / "summary.json")["complete"].get<bool>());
  r = campaign("--status " + out.string());
  EXPECT_NE(r.output.find("complete: 6 / 6 episodes"), std::string::npos) << r.output;
}

TEST_F(CampaignCli, BadSpecsFailWithFilePointerAndReason) {
  json spec = tiny_spec(2);
  spec["scenarios"][0]["episodes"] = -1;
  const std::string file = write_spec(spec);
  CommandResult r = campaign(file + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(file + ": /scenarios/0/episodes:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  r = campaign("--status " + dir_.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("not a campaign directory"), std::string::npos) << r.output;
  r = campaign((dir_ / "missing.json").string());
  EXPECT_EQ(r.status, 2);
}

TEST_F(CampaignCli, RunsWithTheBackendItsSpecSets) {
  // The backend is a configuration value like any other: riccati_ipm runs every episode, in the
  // iterations budget mode at its own iteration rate, and the outcome fields are complete; a
  // backend that does not exist fails the spec check, naming it, before anything runs.
  json spec = tiny_spec(2);
  spec["set"]["/config/loop/solver"] = "riccati_ipm";
  const fs::path out = dir_ / "out";
  CommandResult r = campaign(write_spec(spec) + " --out " + out.string() + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const json summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["complete"].get<bool>());
  ASSERT_EQ(summary["scenarios"].size(), 2u);
  for (const json& s : summary["scenarios"]) {
    EXPECT_EQ(s["completed"], 2) << s.dump();
    EXPECT_EQ(s["errors"], 0) << s.dump();
    EXPECT_EQ(s["collisions"]["real"]["ego_at_fault"], 0) << s.dump();
    EXPECT_GT(s["stop_checks"].get<int>(), 0) << s.dump();
    EXPECT_EQ(s["stop_violations"], 0) << s.dump();
    EXPECT_GT(s["solve_ms"]["count"].get<int>(), 0) << s.dump();
    EXPECT_EQ(s["solver_failures"], 0) << s.dump();
  }
  spec["set"]["/config/loop/solver"] = "no_such_backend";
  r = campaign(write_spec(spec, "bad.json") + " --out " + (dir_ / "bad").string() + " --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no_such_backend"), std::string::npos) << r.output;
}

TEST_F(CampaignCli, EmitsAnSbatchArrayWhoseTasksRunTheirChunk) {
  const std::string spec = write_spec(tiny_spec(3));
  const fs::path out = dir_ / "out";
  CommandResult r = campaign(spec + " --out " + out.string() + " --emit-slurm --chunk-size 4");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string script = read_text(out / "campaign.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-1\n"), std::string::npos) << script;
  EXPECT_NE(script.find("--chunk \"$SLURM_ARRAY_TASK_ID\" --chunk-size 4 --jobs 1"),
            std::string::npos)
      << script;
  // What array task 1 runs: global episodes 4 and 5 (persistent 1 and 2).
  r = campaign(spec + " --out " + out.string() + " --chunk 1 --chunk-size 4 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("chunk 1, 2 episodes to run"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "episodes" / "persistent" / "000001.json"));
  EXPECT_TRUE(fs::exists(out / "episodes" / "persistent" / "000002.json"));
  EXPECT_FALSE(fs::exists(out / "episodes" / "persistent" / "000000.json"));
  r = campaign(spec + " --out " + out.string() + " --chunk 2 --chunk-size 4");
  EXPECT_EQ(r.status, 2);
}

}  // namespace
}  // namespace dtmpc::testing
