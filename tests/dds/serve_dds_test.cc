// `dtmpc serve --dds` across processes: a dashboard process on a domain shows the plans of a
// `dtmpc node` process fed by `dtmpc sim --dds` — on /api/events, with the in-process event schema
// (a `run` event with world and config, a `replan` event per plan whose record is the one the
// sim's log holds for that replan, truth and ticks aside, and a `run_state` when the node is
// gone). Every process is bounded (--run-for, --wait-for-node) and stopped by its pid.

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dds/child_process.h"
#include "dds/dds_test_util.h"
#include "server/server_test_util.h"

namespace dtmpc::dds {
namespace {

TEST(ServeDds, TheDashboardShowsTheNodesPlansWithTheInProcessSchema) {
  const int domain = 114;
  dds::testing::use_loopback_config();
  const std::string d = std::to_string(domain);
  const std::string dir = dds::testing::scratch_dir();
  dtmpc::testing::TempDir user_dir("serve_dds");
  const std::vector<std::string> config = {"--set", "solver.time_budget_s=2.0"};

  std::vector<std::string> serve_args = {
      "--dds",        "phantom_cleared", "--domain", d,           "--scenario-dir",
      user_dir.str(), "--heartbeat-ms",  "200",      "--run-for", "600"};
  dtmpc::testing::ServerProcess serve(serve_args);
  std::vector<std::string> node_argv = {DTMPC_EXE,   "node", "phantom_cleared", "--domain", d,
                                        "--run-for", "600"};
  node_argv.insert(node_argv.end(), config.begin(), config.end());
  auto node = std::make_unique<dds::testing::ChildProcess>(node_argv, dir + "/serve_dds_node");
  const std::string log_file = dir + "/serve_dds_sim.json";
  std::remove(log_file.c_str());
  std::vector<std::string> sim_argv = {
      DTMPC_EXE, "sim",   "--dds",  "phantom_cleared", "--domain",
      d,         "--out", log_file, "--set",           "loop.duration_s=2.0"};
  sim_argv.insert(sim_argv.end(), config.begin(), config.end());
  dds::testing::ChildProcess sim(sim_argv, dir + "/serve_dds_sim");
  ASSERT_EQ(sim.wait(std::chrono::minutes(5)), 0) << sim.output() << node->output();
  EXPECT_EQ(node->stop(), 0) << node->output();

  std::ifstream in(log_file);
  ASSERT_TRUE(in.good()) << sim.output();
  nlohmann::json log;
  in >> log;
  std::map<double, nlohmann::json> sim_records;  // the sim's accepted replans by t_s
  for (const nlohmann::json& s : log["steps"]) {
    if (s["accepted"].get<bool>()) sim_records[s["t_s"].get<double>()] = s;
  }
  ASSERT_GE(sim_records.size(), 3u) << sim.output();

  // The whole history from a new page: the node's run, its replans, its end (idle after the
  // node stopped).
  const std::vector<dtmpc::testing::SseEvent> events = dtmpc::testing::read_events(
      serve,
      [](const std::vector<dtmpc::testing::SseEvent>& e) {
        for (const auto& x : e)
          if (x.type == "run_state") return true;
        return false;
      },
      std::chrono::seconds(60));
  int runs = 0, replans = 0, matched = 0, states = 0;
  int run_id = -1;
  for (const auto& e : events) {
    if (e.type == "hello") continue;
    const nlohmann::json data = nlohmann::json::parse(e.data);
    if (e.type == "run") {
      ++runs;
      run_id = data["run_id"].get<int>();
      EXPECT_EQ(data["kind"], "node");
      EXPECT_EQ(data["scenario"], "phantom_cleared");
      EXPECT_EQ(data["domain"], domain);
      EXPECT_FALSE(data["world"]["routes"].empty());
      EXPECT_EQ(data["config"]["horizon"], log["config"]["horizon"]);
    } else if (e.type == "replan") {
      ++replans;
      EXPECT_EQ(data["run_id"], run_id);
      EXPECT_TRUE(data["emitted_unix_ms"].is_number());
      const auto it = sim_records.find(data["t_s"].get<double>());
      if (it == sim_records.end()) continue;  // a plan the sim did not take (late, or Z-plan)
      ++matched;
      // Every field of the sim's record of this replan but its own numbering and what only the
      // simulator knows is on the page, with the same value.
      for (const auto& [key, value] : it->second.items()) {
        if (key == "truth" || key == "ticks" || key == "index") continue;
        ASSERT_TRUE(data.contains(key)) << "t = " << data["t_s"] << ": no \"" << key << "\"";
        EXPECT_EQ(data[key], value) << "t = " << data["t_s"] << ", \"" << key << "\"";
      }
    } else if (e.type == "run_state") {
      ++states;
      EXPECT_EQ(data["run_id"], run_id);
      EXPECT_EQ(data["state"], "stopped");
      EXPECT_EQ(data["replans"], replans);
      EXPECT_EQ(data["reason"].get<std::string>().rfind("no plan from the node for", 0), 0u);
    }
  }
  EXPECT_EQ(runs, 1) << serve.output();
  EXPECT_EQ(states, 1) << serve.output();
  EXPECT_GE(replans, static_cast<int>(sim_records.size()));
  EXPECT_EQ(matched, static_cast<int>(sim_records.size()));
  const std::optional<int> status = serve.signal_and_wait(SIGTERM, std::chrono::seconds(20));
  ASSERT_TRUE(status) << "dtmpc serve hung on SIGTERM";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << serve.output();
  EXPECT_NE(serve.output().find("showing the plans on /dtmpc/plan of DDS domain " + d),
            std::string::npos)
      << serve.output();
}

TEST(ServeDds, ItStopsByItselfAfterRunFor) {
  dds::testing::use_loopback_config();
  dtmpc::testing::TempDir user_dir("serve_dds_run_for");
  dtmpc::testing::ServerProcess serve(
      {"--dds", "--domain", "115", "--scenario-dir", user_dir.str(), "--run-for", "1.5"});
  EXPECT_TRUE(dtmpc::testing::eventually(
      [&] { return serve.output().find("dtmpc serve: stopped") != std::string::npos; },
      std::chrono::seconds(60)))
      << serve.output();
  EXPECT_NE(serve.output().find("--run-for elapsed, stopping"), std::string::npos)
      << serve.output();
}

}  // namespace
}  // namespace dtmpc::dds
