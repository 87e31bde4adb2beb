#pragma once
// `dtmpc sim --dds`: the closed-loop simulator across processes. It runs the same ticks as
// `dtmpc run` (sim/closed_loop.h, LoopSimulation) but asks a `dtmpc node` on the DDS domain for
// each plan: at every replan it publishes the perception (/dtmpc/objects, /dtmpc/visibility, then
// /dtmpc/ego_state with the pinned inputs) and waits for the Plan answering that ego state's
// stamp. Simulated time stands still while it waits, so the two processes reproduce the
// in-process loop (lockstep); with realtime_factor > 0 it also paces itself to the wall clock.
//
// When no plan comes (no node on the domain, a node that left it while solving, a plan later than
// the node's budget plus plan_margin_s (in the iterations budget mode: wait_for_node_s), a plan
// for other pinned inputs, or one that does not decode) the replan is logged as not accepted with
// the reason, and the vehicle falls back exactly as in `dtmpc run`: it finishes what the last
// accepted plan committed, then brakes on its Z-plan. Every such tick is flagged "fallback" in the
// log. When the node returns, its plans are executed again.

#include <atomic>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "dtmpc/dds/recent_times.h"
#include "dtmpc/dds/ros_graph.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc::dds {

struct SimOptions {
  /// The simulator in the ROS 2 graph (ros_discovery_info, dds/ros_graph.h).
  RosNodeIdentity ros{"dtmpc_sim"};
  std::string frame_id = "map";
  /// How long to wait at the start for a node to appear [s] (it may start later than the sim).
  double wait_for_node_s = 60.0;
  /// Wall time a plan may take beyond the node's solve budget (transport, scheduling) [s].
  double plan_margin_s = 1.0;
  /// 0: run as fast as the node answers; 1: real time; 2: twice as fast, ...
  double realtime_factor = 0.0;
  bool verbose = true;
};

/// Wall-clock cost of the transport, per replan the node answered: from publishing the perception
/// to holding the decoded plan, minus the node's Planner::replan as its plan reports it
/// (SolverSummary replan_ms: setup, solve and evaluation, which the in-process loop waits for
/// too). What remains is what the second process adds to the in-process loop: encoding and
/// decoding both ways, DDS over loopback, the node's input handling and waking and its deadline
/// check (the ROS views are published after the Plan, outside the round trip). [ms]
struct TransportLatency {
  RecentTimes added_ms;
  RecentTimes decode_ms;  ///< of which decoding the Plan in this process
  /// One answered replan, for pooling the figure over runs (dtmpc sim --latency-out).
  struct Sample {
    double time_s = 0.0;         ///< the replan's simulated time [s]
    double round_trip_ms = 0.0;  ///< perception published to plan decoded [ms]
    double replan_ms = 0.0;      ///< the node's Planner::replan, as its plan reports it [ms]
  };
  std::vector<Sample> samples;  ///< every answered replan, in order
};

/// No node appeared within SimOptions::wait_for_node_s.
struct NoNodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs `scenario` with the plans of a node on `domain` (ensure_dds_config() must have run).
/// `progress(t_s, duration_s)` after every replan; `stop` (may be null) ends the run early (the
/// result covers what ran). Throws NoNodeError, DdsError, std::invalid_argument (backend).
RunResult run_dds_simulation(const Scenario& scenario, dds_domainid_t domain,
                             const SimOptions& options, std::ostream& log,
                             const ProgressCallback& progress = {},
                             const std::atomic<bool>* stop = nullptr,
                             TransportLatency* latency = nullptr);

}  // namespace dtmpc::dds
