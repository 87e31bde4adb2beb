// dtmpc sim --dds — the closed-loop simulator across processes (include/dtmpc/dds/dds_sim.h).

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "dtmpc/commonroad/run_judge.h"
#include "dtmpc/dds/dds_sim.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "args.h"
#include "commands.h"
#include "dds_options.h"
#include "run_options.h"

namespace dtmpc::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void stop_sim(int) { g_stop.store(true); }

}  // namespace

int sim_command(int argc, char** argv, int first) {
  ArgParser p("sim",
              "Simulate SCENARIO in closed loop with the plans of a `dtmpc node` on the DDS\n"
              "domain: the same world, sensor and ticks as `dtmpc run`, the same summary, log\n"
              "and exit codes. Publishes the perception, waits for each plan (simulated time\n"
              "stands still meanwhile) and falls back on the Z-plan when none comes. Either\n"
              "process may start first.");
  p.positional("SCENARIO", "scenario name (see scenarios/) or path to a scenario .json file",
               false);
  p.flag("dds", "take the plans from DDS (required: the in-process loop is `dtmpc run`)");
  add_run_options(p);
  add_dds_options(p, "dtmpc_sim");
  p.option("out", "FILE.json", "write the JSON log (as dtmpc run --out) atomically to FILE");
  p.option("latency-out", "FILE.csv",
           "write the transport latency of every answered replan (t_s, round_trip_ms,\n"
           "replan_ms, added_ms = round trip - the node's Planner::replan) atomically to FILE");
  p.option("wait-for-node", "S", "give up when no node answers within S seconds", "60");
  p.option("plan-margin", "S", "wall time a plan may take beyond the node's budget", "1.0");
  p.option("realtime-factor", "F", "0: as fast as the node answers; 1: real time", "0");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;
  if (!p.has("dds")) {
    throw UsageError("dtmpc sim needs --dds (the in-process closed loop is `dtmpc run`)");
  }
  Scenario scenario = load_configured_scenario(p, "phantom_cleared");
  const bool quiet = p.has("quiet");
  dds::SimOptions options;
  options.frame_id = p.get("frame-id");
  options.ros = ros_identity(p);
  options.wait_for_node_s = p.get_double("wait-for-node");
  options.plan_margin_s = p.get_double("plan-margin");
  options.realtime_factor = p.get_double("realtime-factor");
  options.verbose = !quiet;
  if (!(options.wait_for_node_s >= 0.0) || !(options.plan_margin_s >= 0.0) ||
      !(options.realtime_factor >= 0.0)) {
    throw UsageError("--wait-for-node, --plan-margin and --realtime-factor must be >= 0");
  }
  const dds_domainid_t domain = configure_dds(p, "sim", quiet);
  std::cout << "dtmpc sim: " << scenario.name << " (" << to_string(scenario.config.loop.planner)
            << " planner, " << to_string(scenario.config.loop.planner_model) << " model, "
            << scenario.config.loop.solver << ", " << scenario.config.loop.duration_s
            << " s, plans over DDS domain " << domain << ")\n";
  std::signal(SIGINT, stop_sim);
  std::signal(SIGTERM, stop_sim);
  double next_report = 1.0;
  RunResult run;
  dds::TransportLatency latency;
  try {
    run = dds::run_dds_simulation(
        scenario, domain, options, std::cerr,
        [&](double t, double duration) {
          if (quiet || t + 1e-9 < next_report) return;
          std::fprintf(stderr, "  t = %4.1f / %.1f s\n", t, duration);
          next_report = std::floor(t) + 1.0;
        },
        &g_stop, &latency);
  } catch (const dds::NoNodeError& e) {
    std::cerr << "dtmpc sim: " << e.what() << "\n";
    return 1;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  commonroad::judge_commonroad(scenario, &run);
  print_summary(std::cout, run.summary);
  if (!latency.added_ms.empty()) {
    std::printf(
        "transport latency per replan (plan round trip - the node's Planner::replan):\n"
        "  median %.3f ms, p99 %.3f ms, max %.3f ms over %zu plans\n",
        latency.added_ms.quantile(0.5), latency.added_ms.quantile(0.99),
        latency.added_ms.quantile(1.0), latency.added_ms.size());
    std::printf("  of which decoding the Plan here: median %.3f ms, p99 %.3f ms\n",
                latency.decode_ms.quantile(0.5), latency.decode_ms.quantile(0.99));
  }
  if (const auto out = p.maybe("latency-out")) {
    std::string csv = "t_s,round_trip_ms,replan_ms,added_ms\n";
    char line[128];
    for (const dds::TransportLatency::Sample& s : latency.samples) {
      std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.4f\n", s.time_s, s.round_trip_ms,
                    s.replan_ms, s.round_trip_ms - s.replan_ms);
      csv += line;
    }
    write_file_atomically(*out, csv);
  }
  if (const auto out = p.maybe("out")) {
    write_file_atomically(*out, run_log_text(scenario, run));
    std::cout << "log written to " << *out << "\n";
  }
  if (g_stop.load()) {
    std::cerr << "dtmpc sim: stopped at t = " << (run.ticks.empty() ? 0.0 : run.ticks.back().time_s)
              << " s\n";
    return 1;
  }
  return 0;
}

}  // namespace dtmpc::cli
