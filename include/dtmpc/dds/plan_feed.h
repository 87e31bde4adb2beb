#pragma once
// The dashboard's view of the wire: the run-log record of every Plan published
// on /dtmpc/plan of a domain — by a `dtmpc node` or any participant speaking dtmpc_msgs — for
// `dtmpc serve --dds` to forward as SSE `replan` events. The record is the one the dashboard gets
// for a run in its own process (runlog/run_log.h), built from what is on the wire:
//   - the Plan gives plan_record_to_json(): the planner part, index, t_pin_s, verdict and
//     predictions, as the wire carries them (the Plan maps 1:1 to these fields,
//     src/dds/dtmpc_msgs/msg/Plan.msg; the verdict and ellipses are the node's);
//   - "perception" is the node's input, read from /dtmpc/ego_state, /dtmpc/objects and
//     /dtmpc/visibility: the ego state stamped with the plan's t_s and the latest object list
//     and visibility stamped at or before it. Absent when no EgoState of that stamp was seen
//     (e.g. the node is fed nav_msgs/Odometry, or the inputs were rejected).
//     Samples of different writers are not ordered on the wire, so a plan can arrive before the
//     inputs it was made from (an input packet lost and resent, or the first samples on new
//     readers, which under load take a while). A plan is therefore held until every input topic
//     with a matched writer has delivered a sample stamped at or after the plan's t_s, at most
//     kInputWaitS; plans are forwarded in the order they arrived. The simulator's input writers
//     are transient-local and the feed's reliable readers too, so a feed that joins between a
//     replan's inputs and its plan still receives the inputs.
//   - "truth" and "ticks" belong to the simulator (ground truth, executed motion); no node
//     publishes them, so the record has neither.
//
// A background thread takes the samples as they arrive and calls on_record(record, source) for
// every plan, source naming the publisher (a node; another node or a restarted one is another
// publication handle) and the plan's replan number; a plan that does not decode against the
// scenario's configuration (other N, k or planner model, non-finite values) goes to
// on_reject(error naming the field) instead. The callbacks run on that thread and must not block
// for long; the destructor stops and joins it (it wakes the thread at once).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <dds/dds.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc::dds {

/// Who published a plan.
struct PlanSource {
  dds_instance_handle_t publication = 0;  ///< the publishing writer (one per node process)
  int index = -1;                         ///< the node's replan number
};

class PlanFeed {
 public:
  using OnRecord = std::function<void(const nlohmann::json& record, const PlanSource& source)>;
  using OnReject = std::function<void(const std::string& error)>;
  /// Input samples kept per topic to find a plan's perception (at 10 Hz: 6.4 s).
  static constexpr std::size_t kInputHistory = 64;
  /// Longest a plan waits for the inputs of its stamp [s]: what inputs that never come (a
  /// topic published at a lower rate than the plans, a sample the node rejected) cost. Inputs
  /// that come are forwarded at once: a reliable resend on loopback takes milliseconds, the
  /// first samples on new readers under load (a loaded machine) hundreds of them.
  static constexpr double kInputWaitS = 2.0;

  /// Joins `domain` (ensure_dds_config() must have run) with readers of /dtmpc/plan and of the
  /// node's inputs (from any publisher, dds/input_reader.h) and starts the thread. `scenario`
  /// gives the layout the plans must have (N, k, planner model) and the routes and intersections
  /// the inputs refer to. Throws DdsError.
  PlanFeed(dds_domainid_t domain, const Scenario& scenario, OnRecord on_record,
           OnReject on_reject = {});
  ~PlanFeed();
  PlanFeed(const PlanFeed&) = delete;
  PlanFeed& operator=(const PlanFeed&) = delete;

  /// Publishers of /dtmpc/plan currently matched (nodes on the domain).
  int nodes() const;
  int received() const { return received_.load(); }  ///< records handed to on_record
  int rejected() const { return rejected_.load(); }  ///< plans handed to on_reject

 private:
  struct Impl;
  void loop();
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_{false};
  std::atomic<int> received_{0}, rejected_{0};
  std::thread thread_;
};

}  // namespace dtmpc::dds
