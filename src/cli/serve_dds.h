#pragma once
// `dtmpc serve --dds`: the dashboard shows what the nodes of a DDS domain publish. Every node
// session — a publisher of /dtmpc/plan from its first plan until its replan number starts over
// (a restarted node is a new publisher) or it has published nothing for kIdle — is one run on the
// page: a `run` event (kind "node", world and config of the scenario the node was started with),
// a `replan` event per Plan with the record dds::PlanFeed builds (the in-process schema;
// perception from the node's input topics, no truth or ticks: those are the simulator's), and a
// `run_state` "stopped" with a `reason` when the session ends. The run ids come from the run
// manager's sequence. Plans that do not decode against the scenario are reported on stderr
// (the first, then every 100th).

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "dtmpc/dds/plan_feed.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/server/dashboard_server.h"

#include "args.h"

namespace dtmpc::cli {

/// --dds, --domain and --set of `dtmpc serve`.
void add_serve_dds_options(ArgParser& p);
/// With --dds: the scenario of the nodes watched (SCENARIO, default phantom_cleared, a name or a
/// .json path as for `dtmpc node`, with --set applied), and in *o no autostart and, when
/// SCENARIO is not a store name, the default scenario phantom_cleared. Without --dds: nullptr
/// (--domain and --set then are usage errors).
std::shared_ptr<const Scenario> serve_dds_scenario(const ArgParser& p, server::ServerOptions* o);
/// The domain of --domain, else ROS_DOMAIN_ID, else 0; sets up the DDS configuration.
dds_domainid_t serve_dds_domain(const ArgParser& p);

class WireRuns {
 public:
  static constexpr std::chrono::seconds kIdle{5};

  /// Joins `domain` (ensure_dds_config() must have run). Throws dds::DdsError.
  WireRuns(server::DashboardServer& dashboard, std::shared_ptr<const Scenario> scenario,
           dds_domainid_t domain);
  /// Ends the open sessions (run_state "stopped") and leaves the domain.
  ~WireRuns();
  WireRuns(const WireRuns&) = delete;
  WireRuns& operator=(const WireRuns&) = delete;

 private:
  struct Session {
    int run_id = 0;
    int last_index = -1;
    int replans = 0;
    double t_s = 0.0;
    server::SteadyClock::time_point last_plan;
  };
  void on_record(const nlohmann::json& record, const dds::PlanSource& source);
  void on_reject(const std::string& error);
  /// Publishes the session's `run_state` and lets the history drop it. mutex_ held.
  void end_locked(Session& s, const std::string& reason);
  nlohmann::json describe(const Session& s, const char* state) const;
  void watch_idle();

  server::DashboardServer& dashboard_;
  std::shared_ptr<server::SseBroadcaster> events_;
  std::shared_ptr<const Scenario> scenario_;
  dds_domainid_t domain_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::map<dds_instance_handle_t, Session> sessions_;
  int rejected_ = 0;
  std::thread idle_thread_;
  std::unique_ptr<dds::PlanFeed> feed_;  ///< last: its thread calls into the members above
};

}  // namespace dtmpc::cli
