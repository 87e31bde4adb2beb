#pragma once
// The dashboard's view of the wire (issue 10, item 4): the run-log record of every Plan published
// on /dtmpc/plan of a domain — by a `dtmpc node` or any participant speaking dtmpc_msgs — for
// `dtmpc serve --dds` to forward as SSE events. A Plan maps 1:1 to the replan record
// (step_to_json, src/io/run_log.cc), so the page shows a node on the wire under the same names as
// a run in the server's own process.
//
// A background thread takes the plans as they arrive and calls on_record(record, index) with the
// record and the node's replan number; a plan that does not decode against `config` (other N, k
// or planner model, non-finite values) goes to on_reject(error naming the field) instead. The
// callbacks run on that thread and must not block for long; the destructor stops and joins it
// (within about kPoll).

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <dds/dds.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/config.h"

namespace dtmpc::dds {

class PlanFeed {
 public:
  using OnRecord = std::function<void(const nlohmann::json& record, int index)>;
  using OnReject = std::function<void(const std::string& error)>;
  static constexpr std::chrono::milliseconds kPoll{100};

  /// Joins `domain` (ensure_dds_config() must have run) with a reader of /dtmpc/plan (QoS as the
  /// node's writer) and starts the thread. Throws DdsError.
  PlanFeed(dds_domainid_t domain, const RunConfig& config, OnRecord on_record,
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
