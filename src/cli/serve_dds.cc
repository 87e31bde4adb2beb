#include "serve_dds.h"

#include <iostream>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/server/replan_event.h"
#include "dtmpc/server/scenario_store.h"

#include "dds_options.h"

namespace dtmpc::cli {

void add_serve_dds_options(ArgParser& p) {
  p.flag("dds",
         "show the plans of the dtmpc nodes on a DDS domain (topic /dtmpc/plan) instead of "
         "starting a run; SCENARIO is then the nodes' scenario (name or .json path)");
  p.option("domain", "ID", "with --dds: DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  p.repeated("set", "KEY=VALUE", "with --dds: a --set the nodes were started with");
}

std::shared_ptr<const Scenario> serve_dds_scenario(const ArgParser& p, server::ServerOptions* o) {
  if (!p.has("dds")) {
    if (p.maybe("domain") || !p.all("set").empty()) {
      throw UsageError("--domain and --set need --dds");
    }
    return nullptr;
  }
  const std::string name = p.maybe("SCENARIO").value_or("phantom_cleared");
  auto scenario =
      std::make_shared<const Scenario>(commonroad::load_any_scenario(name, p.all("set")));
  o->autostart = false;
  if (!server::ScenarioStore::valid_name(name)) o->default_scenario = "phantom_cleared";
  return scenario;
}

dds_domainid_t serve_dds_domain(const ArgParser& p) { return configure_dds(p, "serve", false); }
WireRuns::WireRuns(server::DashboardServer& dashboard, std::shared_ptr<const Scenario> scenario,
                   dds_domainid_t domain)
    : dashboard_(dashboard),
      events_(dashboard.events()),
      scenario_(std::move(scenario)),
      domain_(domain) {
  idle_thread_ = std::thread([this] { watch_idle(); });
  try {
    feed_ = std::make_unique<dds::PlanFeed>(
        domain, *scenario_,
        [this](const nlohmann::json& r, const dds::PlanSource& s) { on_record(r, s); },
        [this](const std::string& e) { on_reject(e); });
    std::cout << "dtmpc serve: showing the plans on /dtmpc/plan of DDS domain " << domain
              << " (scenario " << scenario_->name << ")\n"
              << std::flush;
  } catch (...) {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    idle_thread_.join();
    throw;
  }
}

WireRuns::~WireRuns() {
  feed_.reset();  // no callback after this
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [handle, s] : sessions_) end_locked(s, "the dashboard stopped");
    sessions_.clear();
  }
  cv_.notify_all();
  idle_thread_.join();
}

nlohmann::json WireRuns::describe(const Session& s, const char* state) const {
  const RunConfig& c = scenario_->config;
  return {{"run_id", s.run_id},
          {"label",
           "dtmpc node on DDS domain " + std::to_string(domain_) + " (" + scenario_->name + ")"},
          {"kind", "node"},
          {"group", ""},
          {"scenario", scenario_->name},
          {"planner", std::string(to_string(c.loop.planner))},
          {"backend", c.loop.solver},
          {"model", std::string(to_string(c.loop.planner_model))},
          {"state", state},
          {"replans", s.replans},
          {"t_s", log_number(s.t_s)},
          {"duration_s", c.loop.duration_s},
          {"realtime_factor", 1.0},
          {"log_available", false},
          {"domain", domain_}};
}

void WireRuns::on_record(const nlohmann::json& record, const dds::PlanSource& source) {
  const server::SteadyClock::time_point made = server::SteadyClock::now();
  std::lock_guard lock(mutex_);
  if (stopping_) return;
  auto it = sessions_.find(source.publication);
  if (it != sessions_.end() && source.index <= it->second.last_index) {
    // The replan number started over: the node restarted its planner (a new simulation).
    end_locked(it->second, "the node's replan number started over");
    sessions_.erase(it);
    it = sessions_.end();
  }
  if (it == sessions_.end()) {
    Session s;
    s.run_id = dashboard_.reserve_run_id();
    nlohmann::json j = describe(s, "running");
    j["world"] = world_to_json(*scenario_, scenario_->config);
    j["config"] = config_to_json(scenario_->config);
    events_->publish("run", s.run_id, j.dump());
    it = sessions_.emplace(source.publication, s).first;
  }
  Session& s = it->second;
  s.last_index = source.index;
  ++s.replans;
  s.t_s = record.value("t_s", s.t_s);
  s.last_plan = made;
  events_->publish("replan", s.run_id, server::replan_event_data(s.run_id, record), made);
}

void WireRuns::on_reject(const std::string& error) {
  std::lock_guard lock(mutex_);
  if (rejected_++ % 100 == 0) {
    std::cerr << "dtmpc serve: rejected a plan on the wire (" << rejected_
              << " so far; it does not fit the scenario " << scenario_->name << "): " << error
              << "\n";
  }
}

void WireRuns::end_locked(Session& s, const std::string& reason) {
  nlohmann::json j = describe(s, "stopped");
  j["reason"] = reason;
  events_->publish("run_state", s.run_id, j.dump());
  events_->mark_run_finished(s.run_id);
}

void WireRuns::watch_idle() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    cv_.wait_for(lock, std::chrono::milliseconds(500));
    const auto now = server::SteadyClock::now();
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      if (now - it->second.last_plan > kIdle) {
        end_locked(it->second, "no plan from the node for " + std::to_string(kIdle.count()) + " s");
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
}

}  // namespace dtmpc::cli
