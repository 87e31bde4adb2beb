// dtmpc node — the planner as a Cyclone DDS participant speaking ROS 2's wire conventions
// (include/dtmpc/dds/node.h, docs/ros2.md).

#include "dtmpc/dds/node.h"

#include <csignal>
#include <cstdio>
#include <iostream>

#include "dtmpc/dds/topics.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "args.h"
#include "commands.h"
#include "dds_options.h"
#include "run_options.h"

namespace dtmpc::cli {
namespace {

dds::PlannerNode* g_node = nullptr;

extern "C" void stop_node(int) {
  if (g_node != nullptr) g_node->request_stop();
}

}  // namespace

int node_command(int argc, char** argv, int first) {
  ArgParser p("node",
              "Run the planner as a Cyclone DDS node that ROS 2 (rmw_cyclonedds_cpp) understands.\n"
              "SCENARIO gives the routes, the vehicle and the planner configuration; the world\n"
              "comes from the input topics. Plans on every new ego state one replan period\n"
              "(k t_s) after the last; stale inputs command the Z-plan. Runs until SIGINT or\n"
              "SIGTERM. Honours CYCLONEDDS_URI; without it, the loopback configuration\n"
              "(src/dds/cyclonedds-loopback.xml) keeps everything on this machine.");
  p.positional("SCENARIO", "scenario name (see scenarios/) or path to a scenario .json file",
               false);
  add_run_options(p);
  add_dds_options(p, "dtmpc_node");
  p.option("stale-after", "S", "inputs older than S seconds are stale", "1.0");
  p.option("sync-window", "S", "wait up to S seconds for objects and visibility of a new ego state",
           "0.05");
  p.option("run-for", "S", "stop after S seconds (default: until SIGINT/SIGTERM)");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;

  const Scenario scenario = load_configured_scenario(p, "phantom_cleared");
  const bool quiet = p.has("quiet");
  dds::NodeOptions options;
  options.frame_id = p.get("frame-id");
  options.ros = ros_identity(p);
  options.stale_after_s = p.get_double("stale-after");
  options.sync_window_s = p.get_double("sync-window");
  if (auto v = p.maybe("run-for")) options.run_for_s = p.get_double("run-for");
  if (!(options.stale_after_s > 0.0)) throw UsageError("--stale-after must be > 0");
  if (!(options.sync_window_s >= 0.0)) throw UsageError("--sync-window must be >= 0");
  options.verbose = !quiet;
  const dds_domainid_t domain = configure_dds(p, "node", quiet);

  dds::PlannerNode node(scenario, domain, options, std::cerr);
  g_node = &node;
  std::signal(SIGINT, stop_node);
  std::signal(SIGTERM, stop_node);
  if (!quiet) {
    std::cerr << "dtmpc node: " << scenario.name << " (" << to_string(scenario.config.loop.planner)
              << " planner, " << to_string(scenario.config.loop.planner_model) << " model, "
              << scenario.config.loop.solver << "); inputs " << dds::topics::kEgoState << " | "
              << dds::topics::kOdometry << ", " << dds::topics::kObjects << ", "
              << dds::topics::kVisibility << ", " << dds::topics::kRoutes << ", "
              << dds::topics::kWeightsOverride << "; plans on " << dds::topics::kPlan << "\n";
  }
  node.run();
  g_node = nullptr;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const dds::NodeStats s = node.stats();
  std::cout << "dtmpc node: " << s.replans << " replans (" << s.accepted << " accepted), "
            << s.stale_commands << " Z-plan commands for stale inputs, " << s.rejected_samples
            << " rejected samples, " << s.route_updates << " route updates\n";
  if (s.wall_s > 0.0) {
    std::printf(
        "dtmpc node: CPU %.3f s over %.1f s wall, of which %.3f s in Planner::replan; beside "
        "the solves %.2f %% of one core\n",
        s.cpu_s, s.wall_s, s.planning_cpu_s, 100.0 * (s.cpu_s - s.planning_cpu_s) / s.wall_s);
  }
  const auto times = [](const char* what, const dds::RecentTimes& t) {
    if (t.empty()) return;
    std::printf("dtmpc node: %s: median %.3f ms, p99 %.3f ms, max %.3f ms over %zu replans\n", what,
                t.quantile(0.5), t.quantile(0.99), t.quantile(1.0), t.size());
  };
  times("Planner::replan beyond setup + solve (scene, evaluation)", s.evaluation_ms);
  times("Plan encoded and written", s.plan_write_ms);
  times("ROS views (paths, markers) encoded and written after it", s.views_write_ms);
  return 0;
}

}  // namespace dtmpc::cli
