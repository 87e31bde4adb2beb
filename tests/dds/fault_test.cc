// Faults across processes: a `dtmpc node` process fed by this test (a "vehicle" participant
// publishing the perception of phantom_cleared, a "monitor" participant reading /dtmpc/plan and
// /diagnostics), and a `dtmpc sim --dds` whose node is stopped and restarted mid-run. In every
// case the processes keep running and say what happened; the sim's log shows every fallback tick.

#include <chrono>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"

#include "dds/child_process.h"
#include "dds/dds_test_util.h"

namespace dtmpc::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// phantom_cleared's perception at t = 0 (one object, the phantom).
Perception first_perception(const Scenario& scenario) {
  World world(scenario);
  Sensor sensor(scenario, scenario.config.sensor);
  EgoTruth ego;
  const Route& route = *scenario.route(scenario.ego.route).route;
  const Eigen::Vector2d p = route.frenet_to_cartesian(scenario.ego.s_m, 0.0);
  ego.state = {p.x(), p.y(), route.heading(scenario.ego.s_m), scenario.ego.speed_mps};
  return sensor.sense(world, ego, scenario.ego.s_m);
}

/// Publishes perception samples as a vehicle would (its own participant, so it can vanish).
class Vehicle {
 public:
  explicit Vehicle(int domain) : participant_(make_participant(domain)) {
    const QosPtr qos = ros_qos();
    ego_ = Writer<msg::EgoState>(participant_.get(), ros_topic(topics::kEgoState), qos.get());
    objects_ = Writer<msg::ObjectList>(participant_.get(), ros_topic(topics::kObjects), qos.get());
    visibility_ =
        Writer<msg::Visibility>(participant_.get(), ros_topic(topics::kVisibility), qos.get());
  }
  /// The node's reliable readers matched (its best-effort ones take no sample of these writers).
  bool matched() const {
    return ego_.matched_reliable() > 0 && objects_.matched_reliable() > 0 &&
           visibility_.matched_reliable() > 0;
  }
  void objects(double t, std::vector<PerceivedObject> objects, bool nan_x = false) {
    OwnedSample<msg::ObjectList> m;
    encode(ObjectsMeasurement{t, std::move(objects)}, kDefaultFrameId, m.get());
    if (nan_x) m->objects._buffer[0].x_m = kNaN;
    objects_.write(*m);
  }
  void visibility(double t, const Perception& p) {
    OwnedSample<msg::Visibility> m;
    encode(VisibilityMeasurement{t, p.ego_visible_m, p.crossing_visible_m}, {}, kDefaultFrameId,
           m.get());
    visibility_.write(*m);
  }
  void ego(double t, const Perception& p) {
    EgoMeasurement e;
    e.time_s = t;
    e.state = p.ego_state;
    OwnedSample<msg::EgoState> m;
    encode(e, kDefaultFrameId, m.get());
    ego_.write(*m);
  }
  /// All three, as the simulator publishes them.
  void perception(double t, const Perception& p) {
    objects(t, p.objects);
    visibility(t, p);
    ego(t, p);
  }

 private:
  Entity participant_;
  Writer<msg::EgoState> ego_;
  Writer<msg::ObjectList> objects_;
  Writer<msg::Visibility> visibility_;
};

struct PlanSeen {
  double t_s = 0.0;
  bool accepted = false;
  std::string note;
  int pinned_steps = 0;        ///< k as the plan states it
  int shared_until_index = 0;  ///< 2k as the plan states it
};

/// Reads what the node publishes.
class Monitor {
 public:
  explicit Monitor(int domain) : participant_(make_participant(domain)) {
    const QosPtr qos = ros_qos();
    plans_ = Reader<msg::Plan>(participant_.get(), ros_topic(topics::kPlan), qos.get());
    diagnostics_ = Reader<msg::DiagnosticArray>(participant_.get(), ros_topic(topics::kDiagnostics),
                                                qos.get());
  }
  bool matched() const { return plans_.matched() > 0 && diagnostics_.matched() > 0; }
  /// The first plan for stamp t (within 1 us) that arrives within `timeout`.
  std::optional<PlanSeen> plan(double t, std::chrono::seconds timeout = std::chrono::seconds(20)) {
    std::optional<PlanSeen> found;
    testing::wait_for(
        [&] {
          plans_.take_all([&](const msg::Plan& m, const dds_sample_info_t&) {
            if (!found && std::abs(m.t_s - t) < 1e-6)
              found = PlanSeen{m.t_s, m.accepted, m.note, m.pinned_steps, m.shared_until_index};
          });
          return found.has_value();
        },
        timeout);
    return found;
  }
  /// Whether a diagnostic status of `level` whose message contains `text` arrives in `timeout`.
  bool diagnostic(uint8_t level, const std::string& text,
                  std::chrono::seconds timeout = std::chrono::seconds(20)) {
    bool seen = false;
    testing::wait_for(
        [&] {
          diagnostics_.take_all([&](const msg::DiagnosticArray& d, const dds_sample_info_t&) {
            for (uint32_t i = 0; i < d.status._length; ++i) {
              const auto& s = d.status._buffer[i];
              if (s.level == level && std::string(s.message).find(text) != std::string::npos) {
                seen = true;
              }
            }
          });
          return seen;
        },
        timeout);
    return seen;
  }

 private:
  Entity participant_;
  Reader<msg::Plan> plans_;
  Reader<msg::DiagnosticArray> diagnostics_;
};

constexpr uint8_t kWarn = 1, kStale = 3;

/// Sends the perception of stamp t until the node answers it with an accepted plan, and returns
/// that plan. A node whose readers have not yet matched the vehicle's writers misses the first
/// samples (volatile QoS) and answers "no object list received yet", or nothing. A repeated
/// sample of stamp t is rejected as not after the previous one while it comes within the stale
/// threshold, and taken as a restarted publisher after the 10 s wait (longer than every
/// threshold here), so the node then plans on it.
std::optional<PlanSeen> first_plan(Vehicle& vehicle, Monitor& monitor, double t,
                                   const Perception& p) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < end) {
    vehicle.perception(t, p);
    // Every answer for t within 10 s (the node's stale-input commands for t repeat each period).
    const auto resend = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < resend) {
      const auto plan = monitor.plan(t, std::chrono::seconds(1));
      if (plan && plan->accepted) return plan;
    }
  }
  return std::nullopt;
}

/// A node on `domain` for phantom_cleared with the given stale threshold [s].
std::unique_ptr<testing::ChildProcess> start_node(int domain, const std::string& tag,
                                                  const std::string& stale_after) {
  testing::use_loopback_config();
  return std::make_unique<testing::ChildProcess>(
      std::vector<std::string>{DTMPC_EXE, "node", "phantom_cleared", "--domain",
                               std::to_string(domain), "--run-for", "300", "--stale-after",
                               stale_after, "--set", "solver.time_budget_s=2.0", "--set",
                               "solver.budget_mode=iterations"},
      testing::scratch_dir() + "fault_node_" + tag);
}

TEST(NodeFaults, BadSamplesAreRejectedNamingTheFieldAndPlanningGoesOn) {
  const int domain = 130;
  // A generous stale threshold: a slow solve on a loaded machine must not make the backwards
  // stamp below look like a restarted publisher.
  auto node_process = start_node(domain, "bad", "5.0");
  testing::ChildProcess& node = *node_process;
  const Scenario scenario = load_scenario("phantom_cleared");
  const Perception p = first_perception(scenario);
  Monitor monitor(domain);
  Vehicle vehicle(domain);
  ASSERT_TRUE(testing::wait_for([&] { return vehicle.matched() && monitor.matched(); },
                                std::chrono::seconds(30)))
      << node.output();
  const auto first = first_plan(vehicle, monitor, 0.0, p);
  ASSERT_TRUE(first) << node.output();
  EXPECT_TRUE(first->accepted) << first->note;

  // A NaN position: the object list is rejected, the next replan runs on the last good one.
  vehicle.objects(0.4, p.objects, /*nan_x=*/true);
  vehicle.visibility(0.4, p);
  vehicle.ego(0.4, p);
  EXPECT_TRUE(monitor.diagnostic(kWarn, "/dtmpc/objects: objects[0].x_m must be finite, got nan"));
  const auto second = monitor.plan(0.4);
  ASSERT_TRUE(second) << node.output();
  EXPECT_TRUE(second->accepted) << second->note;

  // Time going backwards: an ego state older than the last one is rejected.
  vehicle.ego(0.2, p);
  EXPECT_TRUE(monitor.diagnostic(
      kWarn,
      "/dtmpc/ego_state: header.stamp 0.200 s is not after the previous sample's 0.400 s "
      "(time going backwards)"));
  // A negative sigma.
  std::vector<PerceivedObject> bad = p.objects;
  bad[0].sigma_speed_mps = -0.3;
  vehicle.objects(0.8, bad);
  EXPECT_TRUE(
      monitor.diagnostic(kWarn, "objects[0].sigma_speed_mps must be finite and >= 0, got -0.3"));
  vehicle.perception(1.2, p);
  const auto third = monitor.plan(1.2);
  ASSERT_TRUE(third) << node.output();
  EXPECT_TRUE(third->accepted) << third->note;
  EXPECT_FALSE(node.wait(std::chrono::milliseconds(0))) << "the node died:\n" << node.output();
  EXPECT_EQ(node.stop(), 0);
  EXPECT_NE(node.output().find("rejected a sample of /dtmpc/objects"), std::string::npos);
}

TEST(NodeFaults, StaleObjectsCommandTheZPlan) {
  const int domain = 131;
  auto node_process = start_node(domain, "stale", "1.0");
  testing::ChildProcess& node = *node_process;
  const Perception p = first_perception(load_scenario("phantom_cleared"));
  Monitor monitor(domain);
  Vehicle vehicle(domain);
  ASSERT_TRUE(testing::wait_for([&] { return vehicle.matched() && monitor.matched(); },
                                std::chrono::seconds(30)));
  ASSERT_TRUE(first_plan(vehicle, monitor, 0.0, p)) << node.output();
  // Ego states and visibility go on, the object list stops: after 1 s of stamps it is stale.
  vehicle.visibility(1.2, p);
  vehicle.ego(1.2, p);
  const auto stale = monitor.plan(1.2);
  ASSERT_TRUE(stale) << node.output();
  EXPECT_FALSE(stale->accepted);
  EXPECT_EQ(stale->note,
            "stale inputs: objects stamped 1.20 s before the ego state (threshold 1.00 s)");
  EXPECT_TRUE(monitor.diagnostic(kStale, "stale: objects stamped 1.20 s before the ego state"));
  // Fresh objects again: planning resumes.
  vehicle.perception(1.6, p);
  const auto fresh = monitor.plan(1.6);
  ASSERT_TRUE(fresh) << node.output();
  EXPECT_TRUE(fresh->accepted) << fresh->note;
  EXPECT_EQ(node.stop(), 0);
}

TEST(NodeFaults, BeforeTheFirstPlanAStaleCommandStatesTheConfiguredHorizon) {
  // A node (re)started while a vehicle already streams ego states: until the other inputs come it
  // commands the Z-plan with a plan that is not accepted, yet states the configured k and 2k, so
  // a simulator decoding it (dds/adapter.h) reads a refusal, not a malformed plan.
  const int domain = 134;
  auto node_process = start_node(domain, "first_stale", "1.0");
  testing::ChildProcess& node = *node_process;
  const Scenario scenario = load_scenario("phantom_cleared");
  const Perception p = first_perception(scenario);
  Monitor monitor(domain);
  Vehicle vehicle(domain);
  ASSERT_TRUE(testing::wait_for([&] { return vehicle.matched() && monitor.matched(); },
                                std::chrono::seconds(30)));
  std::optional<PlanSeen> stale;
  for (int attempt = 0; attempt < 10 && !stale; ++attempt) {
    vehicle.ego(0.0, p);
    stale = monitor.plan(0.0, std::chrono::seconds(5));
  }
  ASSERT_TRUE(stale) << node.output();
  EXPECT_FALSE(stale->accepted);
  EXPECT_EQ(stale->note, "stale inputs: no object list received yet");
  const int k = scenario.config.ocp.pinned_steps;
  EXPECT_EQ(stale->pinned_steps, k);
  EXPECT_EQ(stale->shared_until_index, 2 * k);
  EXPECT_EQ(node.stop(), 0);
}

TEST(NodeFaults, AVanishedPublisherIsReportedAndItsReturnResumesPlanning) {
  const int domain = 132;
  auto node_process = start_node(domain, "vanish", "1.0");
  testing::ChildProcess& node = *node_process;
  const Perception p = first_perception(load_scenario("phantom_cleared"));
  Monitor monitor(domain);
  {
    Vehicle vehicle(domain);
    ASSERT_TRUE(testing::wait_for([&] { return vehicle.matched() && monitor.matched(); },
                                  std::chrono::seconds(30)));
    ASSERT_TRUE(first_plan(vehicle, monitor, 0.0, p)) << node.output();
    vehicle.perception(0.4, p);
    ASSERT_TRUE(monitor.plan(0.4)) << node.output();
  }  // the vehicle's participant is deleted mid-run
  // Within a replan period past the stale threshold the node commands the Z-plan (stamped with
  // the last ego state) and reports the inputs stale.
  const auto stale = monitor.plan(0.4);
  ASSERT_TRUE(stale) << node.output();
  EXPECT_FALSE(stale->accepted);
  EXPECT_EQ(stale->note.rfind("stale inputs: no ego state for ", 0), 0u) << stale->note;
  EXPECT_TRUE(monitor.diagnostic(kStale, "stale: no ego state for"));
  EXPECT_FALSE(node.wait(std::chrono::milliseconds(0))) << "the node died:\n" << node.output();
  // The publisher comes back, restarting its clock (a new simulation): a new time base after
  // the pause, so the node starts over and plans again.
  Vehicle again(domain);
  ASSERT_TRUE(testing::wait_for([&] { return again.matched(); }, std::chrono::seconds(30)));
  const auto resumed = first_plan(again, monitor, 0.0, p);
  ASSERT_TRUE(resumed) << node.output();
  EXPECT_TRUE(resumed->accepted) << resumed->note;
  EXPECT_EQ(node.stop(), 0);
  EXPECT_NE(node.output().find("ego stamps restarted at 0.000 s after a pause; planner reset"),
            std::string::npos)
      << node.output();
}

TEST(SimFaults, NodeRestartedMidRunTheSimFallsBackAndResumes) {
  const int domain = 133;
  testing::use_loopback_config();
  const std::string dir = testing::scratch_dir();
  const std::string log_file = dir + "/fault_restart.json";
  std::remove(log_file.c_str());
  // The iterations budget: no clock decides whether a plan is accepted, so every replan that is
  // not accepted is one without a node (what the test is about), on any load.
  const std::vector<std::string> config = {"--set", "solver.time_budget_s=2.0",
                                           "--set", "solver.budget_mode=iterations",
                                           "--set", "loop.duration_s=12.0"};
  std::vector<std::string> node_argv = {
      DTMPC_EXE, "node", "phantom_cleared", "--domain", std::to_string(domain), "--run-for", "300"};
  node_argv.insert(node_argv.end(), config.begin(), config.end());
  std::vector<std::string> sim_argv = {
      DTMPC_EXE,           "sim", "--dds", "phantom_cleared", "--domain", std::to_string(domain),
      "--realtime-factor", "1",   "--out", log_file};
  sim_argv.insert(sim_argv.end(), config.begin(), config.end());
  // What the node answers, seen as the sim sees it.
  Entity participant = make_participant(domain);
  const QosPtr qos = ros_qos();
  Reader<msg::Plan> plans(participant.get(), ros_topic(topics::kPlan), qos.get());
  int accepted = 0;
  const auto count_accepted = [&] {
    plans.take_all([&](const msg::Plan& m, const dds_sample_info_t&) { accepted += m.accepted; });
    return accepted;
  };
  auto node = std::make_unique<testing::ChildProcess>(node_argv, dir + "/restart_node_1");
  testing::ChildProcess sim(sim_argv, dir + "/restart_sim");
  // The sim runs on the node's plans for a while, then the node is stopped.
  ASSERT_TRUE(testing::wait_for([&] { return count_accepted() >= 3; }, std::chrono::minutes(3)))
      << sim.output() << node->output();
  EXPECT_EQ(node->stop(), 0) << node->output();
  // The sim falls back and goes on for at least a simulated second (>= 5 replans of k t_s = 0.2 s)
  // without a node: two of its once-a-second progress lines after the fallback notice.
  const auto progress_after_fallback = [&] {
    const std::string out = sim.output();
    const size_t at = out.find("falling back on the last plan's Z-plan");
    if (at == std::string::npos) return 0;
    int lines = 0;
    for (size_t i = out.find("  t = ", at); i != std::string::npos; i = out.find("  t = ", i + 1))
      ++lines;
    return lines;
  };
  ASSERT_TRUE(
      testing::wait_for([&] { return progress_after_fallback() >= 2; }, std::chrono::minutes(3)))
      << sim.output();
  EXPECT_FALSE(sim.wait(std::chrono::milliseconds(0))) << "the sim died:\n" << sim.output();
  node = std::make_unique<testing::ChildProcess>(node_argv, dir + "/restart_node_2");
  const auto sim_exit = sim.wait(std::chrono::minutes(5));
  EXPECT_EQ(sim_exit, 0) << sim.output();
  EXPECT_EQ(node->stop(), 0) << node->output();

  std::ifstream in(log_file);
  ASSERT_TRUE(in.good()) << sim.output();
  nlohmann::json log;
  in >> log;
  const auto& steps = log["steps"];
  const auto& ticks = log["trajectory"];
  const int k = log["config"]["horizon"]["pinned_steps"].get<int>();
  // Accepted plans before the stop, replans without a node, accepted plans again after.
  int phase = 0, missing = 0;
  for (const auto& s : steps) {
    const bool ok = s["accepted"].get<bool>();
    if (phase == 0 && !ok) phase = 1;
    if (phase == 1 && ok) phase = 2;
    if (!ok) {
      ++missing;
      const std::string note = s.value("note", "");
      EXPECT_TRUE(note == "no dtmpc node on the domain" ||
                  note == "the dtmpc node left the domain before answering" ||
                  note.rfind("no plan from the node within", 0) == 0)
          << note;
    }
  }
  EXPECT_EQ(phase, 2) << "the sim did not go from plans to fallback and back";
  EXPECT_GE(missing, 2);
  // Every tick after a replan that had no plan beyond the committed segment is a fallback tick,
  // and no other is: tick j belongs to replan j / k and runs the Z-plan exactly when replan
  // j / k - 1 was not accepted (its committed inputs ran out).
  int fallback = 0;
  for (size_t j = 0; j < ticks.size(); ++j) {
    const size_t replan = j / k;
    const bool expect = replan >= 1 && !steps[replan - 1]["accepted"].get<bool>();
    EXPECT_EQ(ticks[j]["fallback"].get<bool>(), expect) << "tick " << j;
    fallback += ticks[j]["fallback"].get<bool>() ? 1 : 0;
  }
  EXPECT_GT(fallback, 0);
  EXPECT_EQ(log["summary"]["fallback_steps"].get<int>(), fallback);
  EXPECT_EQ(log["summary"]["collisions"].get<int>(), 0);
  EXPECT_NE(sim.output().find("plans from the node again"), std::string::npos) << sim.output();
}

}  // namespace
}  // namespace dtmpc::dds
