// Two processes close the loop over DDS: `dtmpc node` plans and `dtmpc sim --dds` simulates, on
// loopback, and reproduce the in-process closed loop of `dtmpc run` on the paper's scenarios.
//
// Tolerance: the sim waits for each plan (lockstep), every number travels exactly and stamps to
// the nanosecond, so the two loops see the same inputs. Both count the replan budget in solver
// iterations (solver.budget_mode=iterations, the cap floor(2 s x iterations_per_s)), so no clock
// decides whether a replan is accepted and the sim waits for each plan as long as for a node: a
// loaded machine (a wall-clock budget failed here under ctest -j2 in the Docker image: the first
// two replans fell back) cannot turn slow solves into fallbacks. Asserted: the same collisions
// (none), the same number of replans, max deceleration within 0.1 m/s^2 and distance within 0.5 m.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "dds/child_process.h"
#include "dds/dds_test_util.h"

namespace dtmpc::dds {
namespace {

const std::vector<std::string> kOverrides = {"solver.time_budget_s=2.0",
                                             "solver.budget_mode=iterations"};

std::vector<std::string> with_overrides(std::vector<std::string> argv) {
  for (const std::string& o : kOverrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  return argv;
}

/// Runs node and sim on `domain`, `node_first` deciding who starts first; returns the sim's log.
nlohmann::json two_process_run(const std::string& scenario, int domain, bool node_first) {
  testing::use_loopback_config();
  const std::string dir = testing::scratch_dir();
  const std::string tag = scenario + "_" + std::to_string(domain);
  const std::string log_file = dir + "/dds_loop_" + tag + ".json";
  std::remove(log_file.c_str());
  const std::string d = std::to_string(domain);
  const auto node_argv =
      with_overrides({DTMPC_EXE, "node", scenario, "--domain", d, "--run-for", "600", "--quiet"});
  const auto sim_argv = with_overrides({DTMPC_EXE, "sim", "--dds", scenario, "--domain", d, "--out",
                                        log_file, "--wait-for-node", "120"});
  std::unique_ptr<testing::ChildProcess> node, sim;
  if (node_first) node = std::make_unique<testing::ChildProcess>(node_argv, dir + "/node_" + tag);
  sim = std::make_unique<testing::ChildProcess>(sim_argv, dir + "/sim_" + tag);
  if (!node_first) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the sim waits for the node
    node = std::make_unique<testing::ChildProcess>(node_argv, dir + "/node_" + tag);
  }
  EXPECT_TRUE(node->started() && sim->started());
  const std::optional<int> sim_exit = sim->wait(std::chrono::minutes(10));
  EXPECT_EQ(sim_exit, 0) << sim->output();
  EXPECT_TRUE(node->wait(std::chrono::milliseconds(0)) == std::nullopt)
      << "the node exited early:\n"
      << node->output();
  EXPECT_EQ(node->stop(), 0) << node->output();  // SIGTERM ends it cleanly
  std::ifstream in(log_file);
  EXPECT_TRUE(in.good()) << "no log " << log_file << "\n" << sim->output();
  nlohmann::json log;
  if (in.good()) in >> log;
  return log;
}

void expect_same_closed_loop(const std::string& scenario, int domain, bool node_first) {
  const RunResult in_process = run_closed_loop(load_scenario(scenario, kOverrides));
  const nlohmann::json log = two_process_run(scenario, domain, node_first);
  ASSERT_TRUE(log.contains("summary"));
  const nlohmann::json& s = log["summary"];
  EXPECT_EQ(in_process.summary.collisions, 0);
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_EQ(s["replans"].get<int>(), in_process.summary.replans);
  EXPECT_NEAR(s["max_decel_mps2"].get<double>(), in_process.summary.max_decel_mps2, 0.1);
  EXPECT_NEAR(s["distance_travelled_m"].get<double>(), in_process.summary.distance_travelled_m,
              0.5);
  // Every replan was answered: none fell back for want of a plan.
  EXPECT_EQ(s["fallback_steps"].get<int>(), in_process.summary.fallback_steps);
  EXPECT_EQ(log["scenario"], scenario);
  ASSERT_EQ(log["steps"].size(), in_process.steps.size());
  for (size_t i = 0; i < in_process.steps.size(); ++i) {
    EXPECT_EQ(log["steps"][i]["accepted"].get<bool>(), in_process.steps[i].solved) << i;
  }
  std::cout << scenario << ": max decel " << s["max_decel_mps2"] << " (in-process "
            << in_process.summary.max_decel_mps2 << "), distance " << s["distance_travelled_m"]
            << " (in-process " << in_process.summary.distance_travelled_m << ")\n";
}

TEST(TwoProcessLoop, PhantomClearedSimStartsFirst) {
  expect_same_closed_loop("phantom_cleared", 120, /*node_first=*/false);
}

TEST(TwoProcessLoop, SShapeTwoGroupsNodeStartsFirst) {
  expect_same_closed_loop("s_shape_two_groups", 121, /*node_first=*/true);
}

}  // namespace
}  // namespace dtmpc::dds
