#pragma once
// `dtmpc node`: the planner as a DDS participant that ROS 2 (rmw_cyclonedds_cpp) understands
// (docs/ros2.md). It takes its routes, vehicle and planner configuration from a scenario, and the
// world from its input topics; it plans with the same Planner as `dtmpc run`.
//
// When it plans: on a new ego state (EgoState or Odometry) whose stamp is at least one replan
// period (k t_s) after the last replan's, once objects and visibility of at least that stamp have
// arrived or sync_window_s has passed. The plan starts from that ego state; its pinned inputs are
// the ones the ego state reports, else the node's own record of what it commanded (CommandQueue).
//
// What it never does: block or crash on its inputs. A semantically bad sample (NaN, negative
// sigma, a probability outside [0, 1], an unknown route, a stamp not after the previous one) is
// rejected with a diagnostic naming the field, and the node keeps planning on the last good
// inputs. Inputs are stale when no ego state has arrived for stale_after_s (wall clock), or the
// objects or visibility lag the ego state's stamp by more than stale_after_s (or never came):
// the node then says so on /diagnostics and commands the Z-plan (a Plan with accepted = false)
// once per replan period. A failed or late solve is a Plan with accepted = false as well.

#include <atomic>
#include <memory>
#include <ostream>
#include <string>

#include <dds/dds.h>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/recent_times.h"
#include "dtmpc/dds/ros_graph.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc::dds {

struct NodeOptions {
  /// The node in the ROS 2 graph (ros_discovery_info, dds/ros_graph.h); its name also prefixes
  /// the /diagnostics status names ("dtmpc_node: inputs").
  RosNodeIdentity ros{"dtmpc_node"};
  /// header.frame_id of the plan, paths and markers (not of /diagnostics, which has none).
  std::string frame_id = kDefaultFrameId;
  /// Age (wall clock, ego state) or lag behind the ego state's stamp (objects, visibility)
  /// beyond which an input is stale [s].
  double stale_after_s = 1.0;
  /// After a new ego state, how long to wait for objects and visibility of its stamp [s].
  double sync_window_s = 0.05;
  /// Stop after this long [s]; 0 runs until request_stop().
  double run_for_s = 0.0;
  /// Print a line per event (rejected sample, stale inputs, routes) and a summary every 5 s.
  bool verbose = true;
};

struct NodeStats {
  int replans = 0;           ///< plans computed (published with their outcome)
  int accepted = 0;          ///< of which accepted
  int stale_commands = 0;    ///< Z-plan commands for stale inputs
  int rejected_samples = 0;  ///< input samples rejected as semantically bad
  int route_updates = 0;     ///< route maps that changed the planner's routes
  /// CPU budget of the node beside its solves (the 5 % target of docs/ros2.md): wall time of
  /// run(), process CPU during it (user + system, every thread, Cyclone's included) and the
  /// planning thread's CPU inside Planner::replan. [s]
  double wall_s = 0.0;
  double cpu_s = 0.0;
  double planning_cpu_s = 0.0;
  /// Where a replan's wall time goes beside the solve (docs/ros2.md, "Measured figures"):
  /// Planner::replan beyond its reported setup and solve (scene, safety evaluation: the same in
  /// process), encoding and writing the Plan, then the ROS views (paths, markers) after it. [ms]
  RecentTimes evaluation_ms, plan_write_ms, views_write_ms;
};

class PlannerNode {
 public:
  /// Creates the participant on `domain` (ensure_dds_config() must have run) and every reader
  /// and writer; throws DdsError or std::invalid_argument (unknown backend) on failure.
  PlannerNode(const Scenario& scenario, dds_domainid_t domain, NodeOptions options,
              std::ostream& log);
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Runs the loop until request_stop() or run_for_s.
  void run();
  /// Ends run() soon; may be called from a signal handler (sets a flag and triggers the waitset,
  /// as Cyclone's examples do).
  void request_stop();
  NodeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtmpc::dds
