#include "dtmpc/dds/dds_sim.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/planner/command_queue.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc::dds {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration wall(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// The DDS side of the simulator: the perception writers, the route map and the plan reader.
class SimTransport {
 public:
  SimTransport(dds_domainid_t domain, const std::string& frame_id, const RosNodeIdentity& ros)
      : frame_id_(frame_id) {
    participant_ = make_participant(domain);
    const dds_entity_t p = participant_.get();
    const QosPtr qos = ros_qos();
    // The perception writers keep their last samples for readers that join late (the
    // dashboard's feed started after the first replan's inputs, dds/plan_feed.h); the node's
    // readers are volatile and take only what is written after they matched.
    const QosPtr latched = ros_qos(Durability::kTransientLocal);
    const QosPtr perception = ros_qos(Durability::kTransientLocal, 10);
    ego_ = Writer<msg::EgoState>(p, ros_topic(topics::kEgoState), perception.get());
    objects_ = Writer<msg::ObjectList>(p, ros_topic(topics::kObjects), perception.get());
    visibility_ = Writer<msg::Visibility>(p, ros_topic(topics::kVisibility), perception.get());
    routes_ = Writer<msg::RouteArray>(p, ros_topic(topics::kRoutes), latched.get());
    plans_ = Reader<msg::Plan>(p, ros_topic(topics::kPlan), qos.get());
    graph_ = std::make_unique<RosGraphNode>(p, ros);
    graph_->add_reader(plans_.entity());
    for (dds_entity_t w :
         {ego_.entity(), objects_.entity(), visibility_.entity(), routes_.entity()}) {
      graph_->add_writer(w);
    }
    graph_->publish();
    waitset_ = Entity(dds_create_waitset(p), "dds_create_waitset");
    const dds_entity_t cond =
        check(dds_create_readcondition(plans_.entity(), DDS_ANY_STATE), "dds_create_readcondition");
    check(dds_waitset_attach(waitset_.get(), cond, 0), "dds_waitset_attach");
  }

  /// Before the participant goes: the graph to readers that matched since the last replan, and
  /// acknowledged by every matched reader (bounded by kGraphLinger).
  void leave() {
    graph_->publish_to_new_readers();
    graph_->wait_for_acks(kGraphLinger);
  }

  void publish_routes(const Scenario& scenario) {
    OwnedSample<msg::RouteArray> m;
    encode(scenario.routes, 0.0, frame_id_, m.get());
    routes_.write(*m);
  }

  /// A node is there: it publishes plans and reads all three perception topics reliably. Its
  /// best-effort readers of them (dds/input_reader.h) take no sample of these reliable writers;
  /// publishing before its reliable readers have matched would lose the first inputs.
  bool node_matched() const {
    return plans_.matched() > 0 && ego_.matched_reliable() > 0 && objects_.matched_reliable() > 0 &&
           visibility_.matched_reliable() > 0;
  }
  bool plan_writer_matched() const { return plans_.matched() > 0; }

  /// Objects and visibility first, the ego state (the node's trigger) last.
  void publish(const LoopSimulation::Request& r, const Scenario& scenario) {
    graph_->publish_to_new_readers();
    {
      OwnedSample<msg::ObjectList> m;
      encode(ObjectsMeasurement{r.time_s, r.perception.objects}, frame_id_, m.get());
      objects_.write(*m);
    }
    {
      std::vector<std::string> ids;
      for (const IntersectionSpec& x : scenario.intersections) ids.push_back(x.id);
      OwnedSample<msg::Visibility> m;
      encode(VisibilityMeasurement{r.time_s, r.perception.ego_visible_m,
                                   r.perception.crossing_visible_m},
             ids, frame_id_, m.get());
      visibility_.write(*m);
    }
    EgoMeasurement ego;
    ego.time_s = r.time_s;
    ego.state = r.perception.ego_state;
    // The simulated sensor's noise: position and speed, the heading is measured exactly.
    const SensorConfig& s = scenario.config.sensor;
    ego.covariance[0] = ego.covariance[7] = s.ego_sigma_position_m * s.ego_sigma_position_m;
    ego.covariance[21] = s.ego_sigma_speed_mps * s.ego_sigma_speed_mps;
    ego.pinned = r.pinned;
    OwnedSample<msg::EgoState> m;
    encode(ego, frame_id_, m.get());
    ego_.write(*m);
  }

  /// A decoded plan: the step to execute and its record as the node sent it.
  struct Received {
    PlannerStep step;
    ReplanRecord record;
  };

  /// Waits until `deadline` for the plan answering the ego state stamped t_s; older plans (and
  /// stale-input commands for earlier stamps) are dropped. Returns the decoded plan, or nullopt
  /// with *why set.
  std::optional<Received> wait_plan(double t_s, Clock::time_point deadline, const RunConfig& config,
                                    std::string* why) {
    // The stamp travels in nanoseconds: the answer is within a microsecond of t_s.
    const double stamp_s = from_stamp(to_stamp(t_s));
    std::optional<Received> found;
    for (;;) {
      plans_.take_all([&](const msg::Plan& m, const dds_sample_info_t&) {
        // The first answer for the stamp is the node's plan for it; anything after it for the
        // same stamp (a stale-input command) is about a silence that followed.
        if (found || std::abs(m.t_s - stamp_s) > 1e-6) return;
        Received plan;
        std::string error;
        const auto t0 = Clock::now();
        const bool decoded = decode(m, config, &plan.step, &plan.record, &error);
        decode_ms.add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!decoded) {
          *why = "the node's plan was rejected: " + error;
          found.reset();
          return;
        }
        found = std::move(plan);
      });
      if (found || !why->empty()) return found;
      // A node that leaves the domain (killed, restarted) will not answer: no need to wait for
      // the deadline. Checked every kMatchPoll at least.
      if (plans_.matched() == 0) {
        *why = "the dtmpc node left the domain before answering";
        return std::nullopt;
      }
      const auto now = Clock::now();
      if (now >= deadline) return std::nullopt;
      const dds_duration_t timeout =
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::min(deadline - now, kMatchPoll))
              .count();
      check(dds_waitset_wait(waitset_.get(), nullptr, 0, timeout), "dds_waitset_wait");
    }
  }

  RecentTimes decode_ms;

 private:
  static constexpr Clock::duration kMatchPoll = std::chrono::milliseconds(50);
  static constexpr std::chrono::milliseconds kGraphLinger{2000};

  std::string frame_id_;
  Entity participant_;
  Writer<msg::EgoState> ego_;
  Writer<msg::ObjectList> objects_;
  Writer<msg::Visibility> visibility_;
  Writer<msg::RouteArray> routes_;
  Reader<msg::Plan> plans_;
  std::unique_ptr<RosGraphNode> graph_;
  Entity waitset_;
};

/// The log entry of a replan without a usable plan: not accepted, with the reason.
PlannerStep fallback_step(const LoopSimulation::Request& r, const RunConfig& config,
                          const std::string& why) {
  PlannerStep step = no_plan_step(config, r.time_s, why);
  step.x0 = r.x0;
  step.pinned = r.pinned;
  return step;
}

}  // namespace

RunResult run_dds_simulation(const Scenario& scenario, dds_domainid_t domain,
                             const SimOptions& options, std::ostream& log,
                             const ProgressCallback& progress, const std::atomic<bool>* stop,
                             TransportLatency* latency) {
  const RunConfig& cfg = scenario.config;
  // The planner here is only the vehicle's route-following helper (hold, Z-plan inputs).
  const Planner helpers(scenario, make_solver(cfg.loop.solver, backend_options(cfg)));
  LoopSimulation sim(scenario, helpers);
  SimTransport dds(domain, options.frame_id, options.ros);
  dds.publish_routes(scenario);

  const auto waiting_since = Clock::now();
  auto next_notice = waiting_since;
  while (!dds.node_matched()) {
    if (stop != nullptr && stop->load()) return sim.result();
    const auto now = Clock::now();
    if (now - waiting_since > wall(options.wait_for_node_s)) {
      throw NoNodeError("no dtmpc node answered on DDS domain " + std::to_string(domain) +
                        " within " + fixed(options.wait_for_node_s, 0) +
                        " s (start `dtmpc node` with the same --domain / ROS_DOMAIN_ID and "
                        "CYCLONEDDS_URI)");
    }
    if (options.verbose && now >= next_notice) {
      log << "dtmpc sim: waiting for a dtmpc node on DDS domain " << domain << " (topic "
          << ros_topic(topics::kPlan) << ")\n";
      next_notice = now + std::chrono::seconds(5);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (options.verbose) log << "dtmpc sim: node found, running " << scenario.name << "\n";

  const auto start = Clock::now();
  // A node that has not answered yet (at the start, or after it vanished) solves its first plan
  // cold with loop.initial_time_budget_s.
  bool fresh_node = true;
  bool was_absent = false;
  while (!sim.done() && !(stop != nullptr && stop->load())) {
    const LoopSimulation::Request& r = sim.begin_replan();
    std::string why;
    std::optional<SimTransport::Received> plan;
    if (!dds.plan_writer_matched()) {
      why = "no dtmpc node on the domain";
      fresh_node = true;
    } else {
      const auto sent = Clock::now();
      dds.publish(r, scenario);
      const double budget = fresh_node
                                ? std::max(cfg.solver.time_budget_s, cfg.loop.initial_time_budget_s)
                                : cfg.solver.time_budget_s;
      // In the iterations budget mode no clock may change the outcome: wait as long as for a
      // node to appear.
      const double wait_s = cfg.solver.deterministic()
                                ? std::max(budget + options.plan_margin_s, options.wait_for_node_s)
                                : budget + options.plan_margin_s;
      plan = dds.wait_plan(r.time_s, Clock::now() + wall(wait_s), cfg, &why);
      if (plan && latency != nullptr && plan->step.summary.status != SolveStatus::kNotRun) {
        const double round_trip_ms =
            std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
        latency->added_ms.add(round_trip_ms - plan->step.replan_ms);
        latency->samples.push_back({r.time_s, round_trip_ms, plan->step.replan_ms});
      }
      if (!plan && why.empty()) {
        why = "no plan from the node within " + fixed(wait_s, 2) + " s";
        fresh_node = true;
      }
    }
    std::vector<double> executed = r.pinned;  // as the planner takes them (its own copy)
    if (!r.x0.empty())
      clip_pinned_at_standstill(r.x0[StateIndex::kV], cfg.ocp.sample_time_s, &executed);
    if (plan && plan->step.pinned != executed) {
      why = "the node planned for other pinned inputs than the vehicle executes";
      plan.reset();
    }
    if (plan) {
      if (was_absent && options.verbose) {
        log << "dtmpc sim: t = " << fixed(r.time_s, 1) << " s: plans from the node again\n";
      }
      fresh_node = false;
      was_absent = false;
      plan->step.time_s = r.time_s;  // the stamp carried it to the nanosecond; log the sim's own
      // The run's replan number, not the node's (a restarted node counts from 0 again).
      plan->record.index = static_cast<int>(sim.run().steps.size());
      sim.finish_replan(std::move(plan->step), std::move(plan->record));
    } else {
      if (!was_absent && options.verbose) {
        log << "dtmpc sim: t = " << fixed(r.time_s, 1) << " s: " << why
            << "; falling back on the last plan's Z-plan\n";
      }
      was_absent = true;
      sim.finish_replan(fallback_step(r, cfg, why));
    }
    if (options.realtime_factor > 0.0) {
      std::this_thread::sleep_until(start + wall(sim.time_s() / options.realtime_factor));
    }
    if (progress) progress(sim.time_s(), cfg.loop.duration_s);
  }
  if (latency != nullptr) latency->decode_ms = dds.decode_ms;
  dds.leave();
  return sim.result();
}

}  // namespace dtmpc::dds
