#include "dtmpc/dds/node.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "dtmpc/dds/input_reader.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/ros_views.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/planner/command_queue.h"
#include "dtmpc/planner/replan_deadline.h"
#include "dtmpc/planner/replan_record.h"
#include "dtmpc/planner/weight_override.h"
#include "dtmpc/solvers/backend_registry.h"

#include <sys/resource.h>
#include <time.h>

namespace dtmpc::dds {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool same_route(const RouteSpec& a, const RouteSpec& b) {
  return a.speed_limit_mps == b.speed_limit_mps && a.lane_half_width_m == b.lane_half_width_m &&
         a.route->vertices() == b.route->vertices();
}

/// The stamps of one input topic: each sample must be after the previous one ("time going
/// backwards" otherwise), unless the topic was silent for longer than the stale threshold: then
/// its publisher has restarted (a new simulation, a replayed bag) and the stamps start over.
struct StampOrder {
  enum class Verdict { kInOrder, kBackwards, kRestarted };
  std::optional<double> last;
  Clock::time_point received;

  Verdict check(double t, double stale_after_s) const {
    if (!last || t > *last) return Verdict::kInOrder;
    return seconds(Clock::now() - received) > stale_after_s ? Verdict::kRestarted
                                                            : Verdict::kBackwards;
  }
  void accept(double t) {
    last = t;
    received = Clock::now();
  }
};

/// CPU time [s] of the whole process (every thread, user + system).
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// CPU time [s] of the calling thread.
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

std::string backwards(double t, double previous) {
  return "header.stamp " + fixed(t, 3) + " s is not after the previous sample's " +
         fixed(previous, 3) + " s (time going backwards)";
}

}  // namespace

struct PlannerNode::Impl {
  Impl(const Scenario& s, dds_domainid_t domain, NodeOptions o, std::ostream& l);

  void run();
  void drain();
  void take_ego(const EgoMeasurement& m, const char* topic);
  void reject(const std::string& topic, const std::string& error);
  void apply_routes(const std::vector<RouteSpec>& routes);
  void build_planner();
  bool due() const;
  void plan();
  void command_z_plan(const std::string& reason);
  void publish(const PlannerStep& step);
  void publish_diagnostics();
  std::optional<std::string> stale_reason() const;

  NodeOptions opt;
  std::ostream& log;
  // Planning: the scenario the planner refers to (replaced when the route map changes).
  std::unique_ptr<Scenario> scenario;
  std::shared_ptr<std::map<std::string, double>> weights =
      std::make_shared<std::map<std::string, double>>();
  std::unique_ptr<Planner> planner;
  std::unique_ptr<CommandQueue> mirror;
  InputSchema schema;
  double period_s = 0.0;
  int nx = 0;
  // DDS entities (the participant owns them all; members are destroyed before it).
  Entity participant;
  // Measurements from any publisher (input_reader.h); odometry, which the simulator never
  // publishes, best-effort only (a ROS stack's SensorDataQoS and default publishers alike).
  InputReader<msg::EgoState> ego_reader;
  Reader<msg::Odometry> odom_reader;
  InputReader<msg::ObjectList> objects_reader;
  InputReader<msg::Visibility> visibility_reader;
  Reader<msg::RouteArray> routes_reader;
  Reader<msg::ManeuverWeights> weights_reader;
  Writer<msg::Plan> plan_writer;
  Writer<msg::Path> z_path_writer;
  std::vector<Writer<msg::Path>> branch_writers;
  int branches_shown = 0;
  Writer<msg::MarkerArray> markers_writer;
  Writer<msg::DiagnosticArray> diagnostics_writer;
  std::unique_ptr<RosGraphNode> graph;  // after the endpoints it lists
  Entity waitset;
  std::atomic<bool> stop{false};
  // Latest good inputs.
  std::optional<EgoMeasurement> ego;
  StampOrder ego_order, objects_order, visibility_order;
  Clock::time_point ego_received;
  /// When the last replan on an ego state ended: the silence the watchdog judges starts there, so
  /// a solve that outlasts stale_after (a loaded machine) is not followed by a Z-plan for the very
  /// stamp just planned on (the vehicle would take it for the answer).
  Clock::time_point replan_ended;
  bool ego_pending = false;
  Clock::time_point ego_pending_since;
  std::optional<ObjectsMeasurement> objects;
  std::optional<VisibilityMeasurement> visibility;
  // Planning state.
  std::optional<double> last_plan_time;
  std::optional<double> s_hint;
  std::optional<PlannerStep> last_step;
  int index = 0;
  // Health.
  NodeStats stats;
  std::string last_rejection;
  Clock::time_point last_rejection_time;
  std::string last_stale;
  Clock::time_point start = Clock::now();
  Clock::time_point next_watchdog, next_diagnostics, next_summary;
};

PlannerNode::Impl::Impl(const Scenario& s, dds_domainid_t domain, NodeOptions o, std::ostream& l)
    : opt(std::move(o)), log(l), scenario(std::make_unique<Scenario>(s)) {
  build_planner();
  period_s = scenario->config.ocp.pinned_steps * scenario->config.ocp.sample_time_s;
  participant = make_participant(domain);
  const dds_entity_t p = participant.get();
  const QosPtr qos = ros_qos();
  const QosPtr latched = ros_qos(Durability::kTransientLocal);
  ego_reader = InputReader<msg::EgoState>(p, ros_topic(topics::kEgoState));
  odom_reader = Reader<msg::Odometry>(p, ros_topic(topics::kOdometry), sensor_qos().get());
  objects_reader = InputReader<msg::ObjectList>(p, ros_topic(topics::kObjects));
  visibility_reader = InputReader<msg::Visibility>(p, ros_topic(topics::kVisibility));
  routes_reader = Reader<msg::RouteArray>(p, ros_topic(topics::kRoutes), latched.get());
  weights_reader = Reader<msg::ManeuverWeights>(p, ros_topic(topics::kWeightsOverride), qos.get());
  plan_writer = Writer<msg::Plan>(p, ros_topic(topics::kPlan), qos.get());
  z_path_writer = Writer<msg::Path>(p, ros_topic(topics::kZPlanPath), qos.get());
  markers_writer = Writer<msg::MarkerArray>(p, ros_topic(topics::kMarkers), qos.get());
  diagnostics_writer = Writer<msg::DiagnosticArray>(p, ros_topic(topics::kDiagnostics), qos.get());
  graph = std::make_unique<RosGraphNode>(p, opt.ros);
  for (dds_entity_t reader :
       {ego_reader.reliable_entity(), ego_reader.best_effort_entity(), odom_reader.entity(),
        objects_reader.reliable_entity(), objects_reader.best_effort_entity(),
        visibility_reader.reliable_entity(), visibility_reader.best_effort_entity(),
        routes_reader.entity(), weights_reader.entity()}) {
    graph->add_reader(reader);
  }
  for (dds_entity_t writer : {plan_writer.entity(), z_path_writer.entity(), markers_writer.entity(),
                              diagnostics_writer.entity()}) {
    graph->add_writer(writer);
  }
  graph->publish();
  waitset = Entity(dds_create_waitset(p), "dds_create_waitset");
  for (dds_entity_t reader :
       {ego_reader.reliable_entity(), ego_reader.best_effort_entity(), odom_reader.entity(),
        objects_reader.reliable_entity(), objects_reader.best_effort_entity(),
        visibility_reader.reliable_entity(), visibility_reader.best_effort_entity(),
        routes_reader.entity(), weights_reader.entity()}) {
    const dds_entity_t cond =
        check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
    check(dds_waitset_attach(waitset.get(), cond, reader), "dds_waitset_attach");
  }
}

void PlannerNode::Impl::build_planner() {
  auto decision = std::make_unique<WeightOverride>(default_decision_function(*scenario), weights);
  planner = std::make_unique<Planner>(
      *scenario, make_solver(scenario->config.loop.solver, backend_options(scenario->config)),
      std::move(decision));
  mirror = std::make_unique<CommandQueue>(*planner);
  schema = InputSchema::of(*scenario);
  nx = planner->state_dim();
}

void PlannerNode::Impl::run() {
  const Clock::time_point end = opt.run_for_s > 0.0
                                    ? start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(opt.run_for_s))
                                    : Clock::time_point::max();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  next_watchdog = start + period;
  next_diagnostics = start;
  next_summary = start + std::chrono::seconds(5);
  const Clock::time_point run_start = Clock::now();
  const double cpu_start = process_cpu_s();
  while (!stop.load()) {
    Clock::time_point wake = std::min({next_watchdog, next_diagnostics, end});
    if (ego_pending) {
      wake =
          std::min(wake, ego_pending_since + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(opt.sync_window_s)));
    }
    const auto now = Clock::now();
    const dds_duration_t timeout =
        wake > now ? std::chrono::duration_cast<std::chrono::nanoseconds>(wake - now).count() : 0;
    check(dds_waitset_wait(waitset.get(), nullptr, 0, timeout), "dds_waitset_wait");
    if (stop.load() || Clock::now() >= end) break;
    graph->publish_to_new_readers();
    drain();
    if (ego_pending) {
      const bool synced = objects && visibility && objects->time_s >= ego->time_s - 1e-9 &&
                          visibility->time_s >= ego->time_s - 1e-9;
      const bool waited = seconds(Clock::now() - ego_pending_since) >= opt.sync_window_s;
      if (!due()) {
        ego_pending = false;
      } else if (synced || waited) {
        ego_pending = false;
        plan();
      }
    }
    const auto t = Clock::now();
    if (t >= next_watchdog) {
      next_watchdog = t + period;
      if (ego && seconds(t - std::max(ego_received, replan_ended)) > opt.stale_after_s) {
        command_z_plan("no ego state for " + fixed(seconds(t - ego_received), 1) +
                       " s (threshold " + fixed(opt.stale_after_s, 1) + " s)");
      }
    }
    if (t >= next_diagnostics) publish_diagnostics();
    if (opt.verbose && t >= next_summary) {
      next_summary = t + std::chrono::seconds(5);
      log << "dtmpc node: " << stats.replans << " replans (" << stats.accepted << " accepted), "
          << stats.stale_commands << " Z-plan commands for stale inputs, " << stats.rejected_samples
          << " rejected samples"
          << (last_step ? ", last t = " + fixed(last_step->time_s, 1) + " s" : std::string())
          << "\n";
    }
  }
  stats.wall_s = seconds(Clock::now() - run_start);
  stats.cpu_s = process_cpu_s() - cpu_start;
}

void PlannerNode::Impl::reject(const std::string& topic, const std::string& error) {
  ++stats.rejected_samples;
  last_rejection = topic + ": " + error;
  last_rejection_time = Clock::now();
  if (opt.verbose) log << "dtmpc node: rejected a sample of " << last_rejection << "\n";
  publish_diagnostics();
}

void PlannerNode::Impl::take_ego(const EgoMeasurement& m, const char* topic) {
  switch (ego_order.check(m.time_s, opt.stale_after_s)) {
    case StampOrder::Verdict::kBackwards:
      return reject(topic, backwards(m.time_s, *ego_order.last));
    case StampOrder::Verdict::kRestarted:
      // A new time base: plan from scratch (warm start, tracks and commands belong to the old).
      if (opt.verbose) {
        log << "dtmpc node: ego stamps restarted at " << fixed(m.time_s, 3)
            << " s after a pause; planner reset\n";
      }
      build_planner();
      s_hint.reset();
      last_plan_time.reset();
      last_step.reset();
      // Objects and visibility of the old time base would look like news from the future.
      if (objects && objects->time_s > m.time_s + opt.stale_after_s) objects.reset();
      if (visibility && visibility->time_s > m.time_s + opt.stale_after_s) visibility.reset();
      break;
    case StampOrder::Verdict::kInOrder:
      break;
  }
  if (opt.verbose) {
    if (!ego) log << "dtmpc node: first ego state, t = " << fixed(m.time_s, 3) << " s\n";
    if (ego && !last_stale.empty()) log << "dtmpc node: inputs fresh again\n";
  }
  ego_order.accept(m.time_s);
  ego = m;
  ego_received = Clock::now();
  if (!ego_pending) ego_pending_since = ego_received;
  ego_pending = true;
  last_stale.clear();
}

void PlannerNode::Impl::drain() {
  std::string error;
  ego_reader.take_all([&](const msg::EgoState& s, const dds_sample_info_t&) {
    EgoMeasurement m;
    if (!decode(s, schema, &m, &error)) return reject(topics::kEgoState, error);
    take_ego(m, topics::kEgoState);
  });
  odom_reader.take_all([&](const msg::Odometry& s, const dds_sample_info_t&) {
    EgoMeasurement m;
    if (!decode(s, &m, &error)) return reject(topics::kOdometry, error);
    if (planner->state_dim() != 7) m.state.resize(4);  // v_y and r only feed the dynamic model
    take_ego(m, topics::kOdometry);
  });
  objects_reader.take_all([&](const msg::ObjectList& s, const dds_sample_info_t&) {
    ObjectsMeasurement m;
    if (!decode(s, schema, &m, &error)) return reject(topics::kObjects, error);
    if (objects_order.check(m.time_s, opt.stale_after_s) == StampOrder::Verdict::kBackwards) {
      return reject(topics::kObjects, backwards(m.time_s, *objects_order.last));
    }
    objects_order.accept(m.time_s);
    objects = std::move(m);
  });
  visibility_reader.take_all([&](const msg::Visibility& s, const dds_sample_info_t&) {
    VisibilityMeasurement m;
    if (!decode(s, schema, &m, &error)) return reject(topics::kVisibility, error);
    if (visibility_order.check(m.time_s, opt.stale_after_s) == StampOrder::Verdict::kBackwards) {
      return reject(topics::kVisibility, backwards(m.time_s, *visibility_order.last));
    }
    visibility_order.accept(m.time_s);
    visibility = std::move(m);
  });
  routes_reader.take_all([&](const msg::RouteArray& s, const dds_sample_info_t&) {
    std::vector<RouteSpec> routes;
    if (!decode(s, &routes, &error)) return reject(topics::kRoutes, error);
    apply_routes(routes);
  });
  weights_reader.take_all([&](const msg::ManeuverWeights& s, const dds_sample_info_t&) {
    std::map<std::string, double> w;
    if (!decode(s, &w, &error)) return reject(topics::kWeightsOverride, error);
    *weights = std::move(w);
    if (opt.verbose) {
      log << "dtmpc node: maneuver weights "
          << (weights->empty() ? "from F_DT again" : "overridden") << "\n";
    }
  });
}

void PlannerNode::Impl::apply_routes(const std::vector<RouteSpec>& routes) {
  auto next = std::make_unique<Scenario>(*scenario);
  std::string changes;
  for (const RouteSpec& r : routes) {
    bool found = false;
    for (RouteSpec& mine : next->routes) {
      if (mine.id != r.id) continue;
      found = true;
      if (!same_route(mine, r)) {
        mine = r;
        changes += (changes.empty() ? "" : ", ") + r.id + " (changed)";
      }
    }
    if (!found) {
      next->routes.push_back(r);
      changes += (changes.empty() ? "" : ", ") + r.id + " (added)";
    }
  }
  if (changes.empty()) return;  // the map this node already plans on
  // The planner refers to its scenario: build the new one before letting the old go.
  std::unique_ptr<Scenario> old = std::move(scenario);
  scenario = std::move(next);
  std::unique_ptr<Planner> old_planner = std::move(planner);
  std::unique_ptr<CommandQueue> old_mirror = std::move(mirror);
  build_planner();
  s_hint.reset();
  ++stats.route_updates;
  if (opt.verbose) log << "dtmpc node: routes updated: " << changes << " (planner restarted)\n";
}

bool PlannerNode::Impl::due() const {
  return !last_plan_time || ego->time_s >= *last_plan_time + period_s - 1e-6;
}

std::optional<std::string> PlannerNode::Impl::stale_reason() const {
  const double t = ego->time_s;
  if (!objects) return std::string("no object list received yet");
  if (!visibility) return std::string("no visibility received yet");
  if (t - objects->time_s > opt.stale_after_s) {
    return "objects stamped " + fixed(t - objects->time_s, 2) +
           " s before the ego state (threshold " + fixed(opt.stale_after_s, 2) + " s)";
  }
  if (t - visibility->time_s > opt.stale_after_s) {
    return "visibility stamped " + fixed(t - visibility->time_s, 2) +
           " s before the ego state (threshold " + fixed(opt.stale_after_s, 2) + " s)";
  }
  return std::nullopt;
}

void PlannerNode::Impl::plan() {
  const double t = ego->time_s;
  last_plan_time = t;
  if (const auto stale = stale_reason()) return command_z_plan(*stale);
  Perception perception;
  perception.time_s = t;
  perception.ego_state = ego->state;
  perception.objects = objects->objects;
  perception.ego_visible_m = visibility->ego_visible_m;
  perception.crossing_visible_m = visibility->crossing_visible_m;
  PlannerStep step;
  try {
    if (!s_hint) {
      const Route& route = *scenario->route(scenario->ego.route).route;
      s_hint = route.cartesian_to_frenet(ego->state[0], ego->state[1], std::nullopt, 0.0).s;
    }
    const std::vector<double> x0 = planner->mpcc_state(ego->state, *s_hint);
    s_hint = x0.back();
    // Without a report from the vehicle, the pinned inputs are what this node commanded.
    const bool reported = !ego->pinned.empty();
    if (!reported && mirror->empty()) mirror->hold(x0);
    const std::vector<double> pinned = reported ? ego->pinned : mirror->pinned(x0);
    const double cpu0 = thread_cpu_s();
    step = planner->replan(t, x0, pinned, perception);
    stats.planning_cpu_s += thread_cpu_s() - cpu0;
    stats.evaluation_ms.add(step.replan_ms - step.setup_ms - step.summary.wall_time_s * 1e3);
    enforce_replan_deadline(scenario->config, &step);
    if (!reported) {
      mirror->commit(step);
      for (int i = 0; i < scenario->config.ocp.pinned_steps && !mirror->empty(); ++i) mirror->pop();
    }
  } catch (const std::exception& e) {
    step = no_plan_step(scenario->config, t, std::string("planner error: ") + e.what());
    if (opt.verbose) log << "dtmpc node: " << step.note << "\n";
  }
  ++stats.replans;
  if (step.solved) ++stats.accepted;
  replan_ended = Clock::now();
  publish(step);
  last_step = std::move(step);
  publish_diagnostics();
}

void PlannerNode::Impl::command_z_plan(const std::string& reason) {
  // The vehicle falls back on what the last committed plan committed, then its Z-plan: say so with
  // a plan that is not accepted, carrying the last plan (its Z-plan in particular).
  PlannerStep step = last_step ? *last_step : no_plan_step(scenario->config, 0.0, "");
  step.time_s = ego ? ego->time_s : 0.0;
  step.solved = false;
  step.continued = false;
  step.note = "stale inputs: " + reason;
  step.summary = SolveSummary();
  step.setup_ms = 0.0;
  step.replan_ms = 0.0;
  step.summary.solver = scenario->config.loop.solver;
  step.summary.message = step.note;
  ++stats.stale_commands;
  if (opt.verbose && last_stale != reason)
    log << "dtmpc node: " << step.note << "; Z-plan commanded\n";
  last_stale = reason;
  publish(step);
  publish_diagnostics();
}

void PlannerNode::Impl::publish(const PlannerStep& step) {
  const RunConfig& cfg = scenario->config;
  const Clock::time_point t0 = Clock::now();
  const ReplanRecord record = make_replan_record(step, index++, cfg);  // for the Plan and views
  {
    OwnedSample<msg::Plan> m;
    encode(step, record, nx, opt.frame_id, m.get());
    plan_writer.write(*m);
  }
  const Clock::time_point t1 = Clock::now();
  stats.plan_write_ms.add(seconds(t1 - t0) * 1e3);
  const int M = step.plan.num_branches();
  while (static_cast<int>(branch_writers.size()) < M) {
    const QosPtr qos = ros_qos();
    branch_writers.emplace_back(
        participant.get(), ros_topic(topics::branch_path(static_cast<int>(branch_writers.size()))),
        qos.get());
    graph->add_writer(branch_writers.back().entity());
    graph->publish();
  }
  for (int m = 0; m < std::max(M, branches_shown); ++m) {
    OwnedSample<msg::Path> path;
    if (m < M) {
      encode_path(step.plan, m, step.time_s, opt.frame_id, path.get());
    } else {
      encode_path(ZPlan(), step.time_s, cfg.ocp.sample_time_s, opt.frame_id, path.get());  // clear
    }
    branch_writers[m].write(*path);
  }
  branches_shown = M;
  {
    OwnedSample<msg::Path> path;
    encode_path(step.z_plan, step.time_s, cfg.ocp.sample_time_s, opt.frame_id, path.get());
    z_path_writer.write(*path);
  }
  OwnedSample<msg::MarkerArray> markers;
  encode_markers(step, record, cfg, opt.frame_id, markers.get());
  markers_writer.write(*markers);
  stats.views_write_ms.add(seconds(Clock::now() - t1) * 1e3);
}

void PlannerNode::Impl::publish_diagnostics() {
  const auto now = Clock::now();
  next_diagnostics = now + std::chrono::seconds(1);
  DiagnosticEntry inputs{DiagnosticEntry::kOk, opt.ros.name + ": inputs", "ok", {}};
  const bool recent_rejection = !last_rejection.empty() && seconds(now - last_rejection_time) < 5.0;
  std::string missing;  // inputs never received: STALE (no data yet), as diagnostic_updater says
  for (const auto& [have, what] : {std::pair<bool, const char*>{ego.has_value(), "ego state"},
                                   {objects.has_value(), "object list"},
                                   {visibility.has_value(), "visibility"}}) {
    if (!have) missing += (missing.empty() ? "" : ", ") + std::string(what);
  }
  if (!missing.empty()) {
    inputs.level = DiagnosticEntry::kStale;
    inputs.message = "waiting for inputs: no " + missing + " received yet";
  } else if (!last_stale.empty()) {
    inputs.level = DiagnosticEntry::kStale;
    inputs.message = "stale: " + last_stale + "; Z-plan commanded";
  } else if (recent_rejection) {
    inputs.level = DiagnosticEntry::kWarn;
    inputs.message = "rejected " + last_rejection;
  }
  inputs.values = {{"ego_state_age_s", ego ? fixed(seconds(now - ego_received), 3) : "never"},
                   {"ego_state_stamp_s", ego ? fixed(ego->time_s, 3) : "never"},
                   {"objects_stamp_s", objects ? fixed(objects->time_s, 3) : "never"},
                   {"visibility_stamp_s", visibility ? fixed(visibility->time_s, 3) : "never"},
                   {"rejected_samples", std::to_string(stats.rejected_samples)},
                   {"last_rejection", last_rejection},
                   {"stale_after_s", fixed(opt.stale_after_s, 3)}};
  DiagnosticEntry planner_status{
      DiagnosticEntry::kStale, opt.ros.name + ": planner", "no plan yet", {}};
  if (last_step) {
    planner_status.level = last_step->solved ? DiagnosticEntry::kOk : DiagnosticEntry::kWarn;
    planner_status.message = last_step->solved ? "accepted" : last_step->note;
  }
  planner_status.values = {
      {"replans", std::to_string(stats.replans)},
      {"accepted", std::to_string(stats.accepted)},
      {"stale_commands", std::to_string(stats.stale_commands)},
      {"route_updates", std::to_string(stats.route_updates)},
      {"backend", scenario->config.loop.solver},
      {"status", last_step ? std::string(to_string(last_step->summary.status)) : "not_run"},
      {"solve_ms", last_step ? fixed(last_step->summary.wall_time_s * 1e3, 3) : "0"},
      {"t_s", last_step ? fixed(last_step->time_s, 3) : "0"}};
  OwnedSample<msg::DiagnosticArray> d;
  encode_diagnostics({inputs, planner_status}, ego ? ego->time_s : 0.0, "dtmpc node", d.get());
  diagnostics_writer.write(*d);
}

PlannerNode::PlannerNode(const Scenario& scenario, dds_domainid_t domain, NodeOptions options,
                         std::ostream& log)
    : impl_(std::make_unique<Impl>(scenario, domain, std::move(options), log)) {}

PlannerNode::~PlannerNode() = default;

void PlannerNode::run() { impl_->run(); }

void PlannerNode::request_stop() {
  impl_->stop.store(true);
  if (impl_->waitset) (void)dds_waitset_set_trigger(impl_->waitset.get(), true);
}

NodeStats PlannerNode::stats() const { return impl_->stats; }

}  // namespace dtmpc::dds
