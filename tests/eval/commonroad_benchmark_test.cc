// dtmpc commonroad-benchmark (eval/commonroad_benchmark.h): the scenario list
// of files and folders, and the command end to end on the shipped BSD-3
// samples (both formats) and on the format fixtures: the summary's keys and
// counts, one record per scenario, a refusal with its reason, the solution
// files valid against CommonRoad's schema, resuming, refusing another
// benchmark's directory, a hang as a timeout, the Slurm script.

#include "dtmpc/eval/commonroad_benchmark.h"

#include <filesystem>
#include <fstream>
#include <numeric>

#include <gtest/gtest.h>

#include "campaign/cli_test_util.h"

namespace dtmpc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::read_json;
using testing::read_text;
using testing::run_command;

const std::string kDtmpc = DTMPC_BINARY;
const std::string kSamples = DTMPC_COMMONROAD_DIR;
const std::string kFixtures = DTMPC_COMMONROAD_FIXTURES;

std::vector<std::string> xml_stems(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".xml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(BenchmarkScenarios, FilesAndFoldersInNameOrderEachOnceWithUniqueNames) {
  const fs::path tmp = fs::temp_directory_path() / ("dtmpc_bench_list_" + std::to_string(getpid()));
  fs::create_directories(tmp / "a");
  fs::create_directories(tmp / "b");
  for (const char* f : {"a/Y.xml", "a/X.xml", "b/X.xml", "a/notes.txt"})
    std::ofstream(tmp / f) << "x";
  const std::vector<BenchmarkScenario> s = benchmark_scenarios(
      {(tmp / "a").string(), (tmp / "b" / "X.xml").string(), (tmp / "a" / "X.xml").string()});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "X");
  EXPECT_EQ(s[1].name, "Y");
  EXPECT_EQ(s[2].name, "X~2");  // b/X.xml; a/X.xml given twice counts once
  EXPECT_EQ(s[2].file, (tmp / "b" / "X.xml").string());
  EXPECT_THROW(benchmark_scenarios({(tmp / "missing").string()}), std::runtime_error);
  fs::create_directories(tmp / "empty");
  EXPECT_THROW(benchmark_scenarios({(tmp / "empty").string()}), std::runtime_error);
  fs::remove_all(tmp);
}

TEST(BenchmarkSummary, CountsRatesAndCategories) {
  BenchmarkConfig c;
  const std::vector<json> records = {
      {{"name", "a"}, {"category", "solved"}, {"imported", true}, {"has_planning_problem", true}},
      {{"name", "b"},
       {"category", "rear-ended"},
       {"imported", true},
       {"has_planning_problem", true}},
      {{"name", "c"},
       {"category", "refused"},
       {"imported", false},
       {"has_planning_problem", false},
       {"file", "/data/set/c.xml"},
       {"reason", "/data/set/c.xml:3: the file has no <planningProblem>"}},
      {{"name", "d"},
       {"category", "timeout"},
       {"imported", false},
       {"has_planning_problem", true}}};
  const json s = benchmark_summary(c, records);
  EXPECT_EQ(s["scenarios"], 4);
  EXPECT_EQ(s["with_planning_problem"], 3);
  EXPECT_EQ(s["imported"], 2);
  EXPECT_EQ(s["solved"], 1);
  EXPECT_DOUBLE_EQ(s["solve_rate"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(s["timeouts"], 1);
  EXPECT_EQ(s["by_category"]["rear-ended"], 1);
  EXPECT_EQ(s["by_category"]["hit ahead"], 0);
  // The reason names the file without its folder.
  EXPECT_EQ(s["rows"][2]["reason"].get<std::string>(),
            "c.xml:3: the file has no <planningProblem>");
  const std::string md = benchmark_summary_md(s);
  EXPECT_NE(md.find("| dt | 4 | 3 | 2 (50.0 %) | 1 | 33.3 % | 0 | 1 |"), std::string::npos) << md;
}

class BenchmarkCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("dtmpc_cr_bench_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    first_ = new CommandResult(run_command(kDtmpc + " commonroad-benchmark " + kSamples + " " +
                                           kFixtures + "/map_without_planning_problem.xml --out " +
                                           (dir_ / "out").string() + " --jobs 2"));
  }
  static void TearDownTestSuite() {
    delete first_;
    fs::remove_all(dir_);
  }
  static fs::path dir_;
  static CommandResult* first_;
};
fs::path BenchmarkCli::dir_;
CommandResult* BenchmarkCli::first_ = nullptr;

TEST_F(BenchmarkCli, TheSummaryCountsEveryScenario) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const json s = read_json(dir_ / "out" / "summary.json");
  for (const char* key : {"scenarios", "imported", "solved", "solve_rate", "by_category"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  const std::vector<std::string> samples = xml_stems(kSamples);
  const int n = static_cast<int>(samples.size()) + 1;
  EXPECT_EQ(s["scenarios"], n);
  EXPECT_EQ(s["with_planning_problem"], n - 1);  // the map has none
  EXPECT_EQ(s["imported"], n - 1);               // both formats
  EXPECT_EQ(s["crashes"], 0);
  EXPECT_EQ(s["timeouts"], 0);
  int total = 0;
  for (const auto& [k, v] : s["by_category"].items()) total += v.get<int>();
  EXPECT_EQ(total, n);
  EXPECT_EQ(s["by_category"]["refused"], 1);
  EXPECT_DOUBLE_EQ(s["solve_rate"].get<double>(), s["solved"].get<double>() / (n - 1));
  // One record per scenario, every imported one judged on all four rules.
  for (const std::string& name : samples) {
    SCOPED_TRACE(name);
    const json r = read_json(dir_ / "out" / "scenarios" / (name + ".json"));
    EXPECT_TRUE(r["imported"].get<bool>());
    for (const char* k : {"collision_free", "goal_reached", "ks_feasible", "on_road", "min_gap_m",
                          "max_decel_mps2", "solve_ms_median", "solve_ms_max", "category"}) {
      EXPECT_TRUE(r.contains(k)) << k;
    }
  }
  const json refused = read_json(dir_ / "out" / "scenarios" / "map_without_planning_problem.json");
  EXPECT_EQ(refused["category"], "refused");
  EXPECT_NE(refused["reason"].get<std::string>().find(
                "map_without_planning_problem.xml:3: the file has no <planningProblem>"),
            std::string::npos)
      << refused.dump();
  // The table printed is summary.md.
  EXPECT_NE(first_->output.find(read_text(dir_ / "out" / "summary.md")), std::string::npos);
}

TEST_F(BenchmarkCli, EverySolvedScenarioHasASolutionThatValidates) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  int solutions = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "out" / "solutions")) {
    ++solutions;
    const CommandResult x = run_command("xmllint --noout --schema " + kSamples +
                                        "/CommonRoadSolution_schema.xsd " + e.path().string());
    EXPECT_EQ(x.status, 0) << e.path() << ": " << x.output;
    EXPECT_NE(read_text(e.path()).find("benchmark_id=\"KS1:SM1:"), std::string::npos);
  }
  EXPECT_EQ(solutions, read_json(dir_ / "out" / "summary.json")["solved"].get<int>());
}

TEST_F(BenchmarkCli, RunningAgainResumesAndAnotherBenchmarkIsRefused) {
  ASSERT_EQ(first_->status, 0) << first_->output;
  const std::string before = read_text(dir_ / "out" / "summary.json");
  const CommandResult again =
      run_command(kDtmpc + " commonroad-benchmark " + kSamples + " " + kFixtures +
                  "/map_without_planning_problem.xml --out " + (dir_ / "out").string());
  ASSERT_EQ(again.status, 0) << again.output;
  const int n = static_cast<int>(xml_stems(kSamples).size()) + 1;
  EXPECT_NE(again.output.find(std::to_string(n) + " of " + std::to_string(n) +
                              " scenarios already done; running 0"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(read_text(dir_ / "out" / "summary.json"), before);
  const CommandResult other =
      run_command(kDtmpc + " commonroad-benchmark " + kSamples + " --planner conventional --out " +
                  (dir_ / "out").string());
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("holds another benchmark"), std::string::npos) << other.output;
}

TEST_F(BenchmarkCli, AScenarioOverItsTimeLimitIsATimeoutNotAHang) {
  const CommandResult r =
      run_command(kDtmpc + " commonroad-benchmark " + kSamples + "/USA_US101-4_1_T-1.xml" +
                  " --timeout 1 --quiet --out " + (dir_ / "timeout").string());
  EXPECT_EQ(r.status, 1) << r.output;  // a timeout makes the command fail
  const json rec = read_json(dir_ / "timeout" / "scenarios" / "USA_US101-4_1_T-1.json");
  EXPECT_EQ(rec["category"], "timeout") << rec.dump();
  EXPECT_EQ(read_json(dir_ / "timeout" / "summary.json")["timeouts"], 1);
}

TEST_F(BenchmarkCli, TheSlurmScriptRunsChunksOfTheRecordedBenchmark) {
  const std::string out = (dir_ / "slurm").string();
  const CommandResult r = run_command(kDtmpc + " commonroad-benchmark " + kSamples +
                                      " --emit-slurm --chunk-size 2 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string script = read_text(fs::path(out) / "benchmark.sbatch");
  const int chunks = (static_cast<int>(xml_stems(kSamples).size()) + 1) / 2;
  EXPECT_NE(script.find("#SBATCH --array=0-" + std::to_string(chunks - 1)), std::string::npos)
      << script;
  EXPECT_NE(
      script.find("commonroad-benchmark --resume '" + out + "' --chunk \"$SLURM_ARRAY_TASK_ID\""),
      std::string::npos)
      << script;
  // A task's command runs its chunk only (here chunk 0: two scenarios).
  const CommandResult task = run_command(kDtmpc + " commonroad-benchmark --resume " + out +
                                         " --chunk 0 --chunk-size 2 --quiet");
  ASSERT_EQ(task.status, 0) << task.output;
  int records = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(fs::path(out) / "scenarios"))
    ++records;
  EXPECT_EQ(records, 2);
}

}  // namespace
}  // namespace dtmpc
