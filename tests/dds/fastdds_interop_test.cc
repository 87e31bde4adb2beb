// dtmpc against a second DDS vendor: eProsima Fast DDS 2.9, ROS 2's default middleware
// (rmw_fastrtps_cpp), with types fastddsgen generated from the test's own IDL
// (tests/dds/fastdds/ros2_types.idl, written by hand, not by dtmpc's .msg -> IDL generator). Three
// processes on loopback without multicast — `dtmpc node`, `dtmpc sim --dds` and the Fast DDS
// program (tests/dds/fastdds/peer.cc) — on a domain no one else uses:
//   (a) while node and sim run phantom_cleared in lockstep, the Fast DDS program subscribes to
//       the plan, the paths, the markers, /diagnostics and ros_discovery_info with ROS 2's QoS;
//       every plan it decodes equals the simulator's log record of that replan field for field,
//       the paths and markers draw its branches, the first /diagnostics are STALE, the
//       endpoints it discovered carry ROS 2's names, QoS, XCDR1 and type hashes, and the graph
//       information names the node and its endpoints by the GUIDs Fast DDS saw on the wire;
//   (b) then it publishes Odometry through a reliable and a best-effort writer, an ObjectList and
//       a Visibility, and the node plans from them: the plan for the simulator's first
//       perception equals the simulator's first replan, the best-effort writer's odometry is
//       planned from, and a NaN position is refused on /diagnostics.
// A changed topic or type name, QoS or encoding on dtmpc's side fails (a) or (b). Node and sim
// publish the graph layout of Iron and later (--ros-distro jazzy), whatever a shell's ROS_DISTRO.
// Every wait is bounded; the children bound their own lives (--run-for, --wait-for-node, the peer's
// 900 s).

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/dds/entities.h"
#include "dtmpc/planner/command_queue.h"
#include "dtmpc/planner/decision.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/planner/replan_record.h"
#include "dtmpc/planner/weight_override.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"
#include "dtmpc/solvers/backend_registry.h"

#include "dds/child_process.h"
#include "dds/dds_test_util.h"
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace dtmpc::dds {
namespace {

using nlohmann::json;

const std::vector<std::string> kOverrides = {"solver.time_budget_s=2.0",
                                             "solver.budget_mode=iterations"};
constexpr const char* kFrame = "dtmpc_test_frame";
/// nav_msgs/msg/Path's RIHS01 hash as rosidl computes it (type_hash_test.cc has its source).
constexpr const char* kPathHash =
    "typehash=RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b;";

/// A domain in 211-232 whose first participant's ports are free: no one else is on it (Fast DDS
/// cannot carry the discovery tag that separates the other tests' runs).
int free_domain() {
  for (int k = 0; k < 22; ++k) {
    const int d = 211 + (static_cast<int>(::getpid()) + k) % 22;
    bool free = true;
    for (int port : {7400 + 250 * d + 10, 7400 + 250 * d + 11}) {
      const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<uint16_t>(port));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      free = free && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
      ::close(fd);
    }
    if (free) return d;
  }
  return -1;
}

json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) return json();
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

std::vector<std::string> with_overrides(std::vector<std::string> argv) {
  for (const std::string& o : kOverrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  return argv;
}

bool output_has(const testing::ChildProcess& p, const std::string& text) {
  return p.output().find(text) != std::string::npos;
}

/// Compares a record decoded by Fast DDS with the run log's: numbers after the log's rounding
/// (dtmpc::log_number; the predictions' columns with their own digits), everything else exactly,
/// and the same keys but for the simulator's own (perception, truth, ticks). Appends each
/// difference to *diff.
void compare(const json& wire, const json& log, const std::string& path, std::string* diff) {
  if (diff->size() > 4000) return;
  const auto differ = [&](const std::string& what) { *diff += path + ": " + what + "\n"; };
  if (wire.is_number() && log.is_number()) {
    const bool prediction_column = path.find("predictions") != std::string::npos &&
                                   path.find("existence_probability") == std::string::npos &&
                                   path.find("length_m") == std::string::npos &&
                                   path.find("width_m") == std::string::npos;
    const int digits = prediction_column ? kPredictionSignificantDigits : kLogSignificantDigits;
    const json rounded = wire.is_number_float() ? log_number(wire.get<double>(), digits) : wire;
    // A value a rounding error away from a half-way point (the log rounds the value it computed,
    // e.g. s -> ms, the wire carries it computed once more) rounds either way: both are right.
    const auto rounds_to_log = [&](double factor) {
      return log_number(wire.get<double>() * factor, digits) == log;
    };
    if (rounded != log &&
        !(wire.is_number_float() && (rounds_to_log(1.0 + 1e-12) || rounds_to_log(1.0 - 1e-12)))) {
      differ(wire.dump() + " (" + rounded.dump() + ") vs " + log.dump());
    }
    return;
  }
  if (wire.type() != log.type()) return differ(wire.dump() + " vs " + log.dump());
  if (wire.is_array()) {
    if (wire.size() != log.size()) {
      return differ(std::to_string(wire.size()) + " vs " + std::to_string(log.size()) +
                    " elements");
    }
    for (size_t i = 0; i < wire.size(); ++i) {
      compare(wire[i], log[i], path + "[" + std::to_string(i) + "]", diff);
    }
    return;
  }
  if (wire.is_object()) {
    for (const auto& [key, value] : wire.items()) {
      if (!log.contains(key)) {
        differ("'" + key + "' decoded but not in the log");
        continue;
      }
      compare(value, log[key], path + "." + key, diff);
    }
    for (const auto& [key, value] : log.items()) {
      if (path.empty() && (key == "perception" || key == "truth" || key == "ticks")) continue;
      if (!wire.contains(key)) differ("'" + key + "' in the log but not decoded");
    }
    return;
  }
  if (wire != log) differ(wire.dump() + " vs " + log.dump());
}

/// The first plan of `plans` (decoded by Fast DDS) answering stamp t (accepted, if
/// `accepted_only`), or null.
json plan_at(const json& plans, double t, bool accepted_only = false) {
  for (const json& p : plans) {
    if (accepted_only && !p["accepted"].get<bool>()) continue;
    if (std::abs(p["t_s"].get<double>() - t) < 1e-6) return p;
  }
  return json();
}

/// `perception` at full precision in the run log's perception schema (for the Fast DDS program).
json to_json(const Perception& perception) {
  json objects = json::array();
  for (const PerceivedObject& o : perception.objects) {
    const Eigen::Matrix2d& c = o.covariance;
    objects.push_back({{"id", o.id},
                       {"route", o.route},
                       {"group", o.group},
                       {"x_m", o.x_m},
                       {"y_m", o.y_m},
                       {"heading_rad", o.heading_rad},
                       {"speed_mps", o.speed_mps},
                       {"s_on_route_m", o.s_on_route_m},
                       {"covariance_m2", {{c(0, 0), c(0, 1)}, {c(1, 0), c(1, 1)}}},
                       {"sigma_speed_mps", o.sigma_speed_mps},
                       {"existence_probability", o.existence_probability},
                       {"length_m", o.length_m},
                       {"width_m", o.width_m}});
  }
  const std::vector<double>& x = perception.ego_state;
  return {{"t_s", perception.time_s},
          {"ego", {{"x_m", x[0]}, {"y_m", x[1]}, {"psi_rad", x[2]}, {"v_mps", x[3]}}},
          {"ego_visible_m", perception.ego_visible_m},
          {"crossing_visible_m", perception.crossing_visible_m},
          {"objects", objects}};
}

/// The replan a node makes from `perception` after it started over (a fresh planner) when the
/// vehicle reports no pinned inputs (nav_msgs/Odometry has none): it pins the inputs that hold the
/// measured state (CommandQueue::hold, docs/ros2.md). Computed in this process as the reference.
PlannerStep fresh_replan(const Scenario& scenario, const Perception& perception) {
  Planner planner(
      scenario, make_solver(scenario.config.loop.solver, backend_options(scenario.config)),
      std::make_unique<WeightOverride>(default_decision_function(scenario),
                                       std::make_shared<std::map<std::string, double>>()));
  CommandQueue commands(planner);
  const std::vector<double>& x = perception.ego_state;
  const double s = scenario.route(scenario.ego.route)
                       .route->cartesian_to_frenet(x[0], x[1], std::nullopt, 0.0)
                       .s;
  const std::vector<double> x0 = planner.mpcc_state(x, s);
  commands.hold(x0);
  return planner.replan(perception.time_s, x0, commands.pinned(x0), perception);
}

/// `wire` against a run-log record `ref` (rounded to 6 significant digits): numbers within a
/// relative 1e-5 (the rounding, and the yaw the node decodes from a quaternion), the rest equal.
void expect_close(const json& wire, const json& ref, const std::string& path) {
  if (wire.is_number() && ref.is_number()) {
    const double a = wire.get<double>(), b = ref.get<double>();
    EXPECT_NEAR(a, b, 1e-5 * std::max(1.0, std::abs(b))) << path;
  } else if (wire.is_array() && ref.is_array()) {
    ASSERT_EQ(wire.size(), ref.size()) << path;
    for (size_t i = 0; i < wire.size(); ++i) {
      expect_close(wire[i], ref[i], path + "[" + std::to_string(i) + "]");
    }
  } else if (wire.is_object() && ref.is_object()) {
    for (const auto& [key, value] : ref.items()) {
      ASSERT_TRUE(wire.contains(key)) << path << "." << key;
      expect_close(wire[key], value, path + "." + key);
    }
  } else {
    EXPECT_EQ(wire, ref) << path;
  }
}

/// The endpoints of `participant` (a GUID prefix) Fast DDS discovered, by topic.
std::multimap<std::string, json> endpoints_of(const json& endpoints,
                                              const std::string& participant) {
  std::multimap<std::string, json> out;
  for (const auto& [guid, e] : endpoints.items()) {
    if (e["participant"] != participant) continue;
    json with_guid = e;
    with_guid["guid"] = guid;
    out.emplace(e["topic"].get<std::string>(), with_guid);
  }
  return out;
}

/// The participant (GUID) that has a `kind` endpoint on `topic`; "" if none.
std::string participant_with(const json& endpoints, const std::string& kind,
                             const std::string& topic) {
  for (const auto& [guid, e] : endpoints.items()) {
    if (e["kind"] == kind && e["topic"] == topic) return e["participant"];
  }
  return "";
}

/// ros_discovery_info of `participant`: one node named `name` in "/", listing exactly the
/// participant's readers and writers Fast DDS discovered (but the ros_discovery_info writer).
void expect_graph(json& listen, const std::string& participant, const std::string& name) {
  SCOPED_TRACE("ros_discovery_info of " + name);
  ASSERT_TRUE(listen["graph"].contains(participant)) << listen["graph"].dump(1);
  json& info = listen["graph"][participant];
  ASSERT_EQ(info["nodes"].size(), 1u);
  json& node = info["nodes"][0];
  EXPECT_EQ(node["name"], name);
  EXPECT_EQ(node["namespace"], "/");
  std::set<std::string> readers, writers;
  for (const auto& [topic, e] : endpoints_of(listen["endpoints"], participant)) {
    if (topic == "ros_discovery_info") continue;
    (e["kind"] == "reader" ? readers : writers).insert(e["guid"].get<std::string>());
  }
  EXPECT_FALSE(writers.empty());
  EXPECT_EQ(node["readers"].get<std::set<std::string>>(), readers);
  EXPECT_EQ(node["writers"].get<std::set<std::string>>(), writers);
}

TEST(FastDdsInterop, PlansPathsMarkersDiagnosticsAndGraphToFastDdsAndOdometryObjectsFromIt) {
  const int domain = free_domain();
  ASSERT_GT(domain, 0) << "no free DDS domain in 211-232";
  // The loopback configuration without a discovery tag (Fast DDS has none).
  setenv("CYCLONEDDS_URI", kLoopbackConfig, /*overwrite=*/1);
  const std::string dir = testing::scratch_dir();
  const std::string d = std::to_string(domain);
  const std::string sim_log = dir + "fastdds_sim.json", listen_out = dir + "fastdds_listen.json",
                    publish_out = dir + "fastdds_publish.json",
                    inputs_file = dir + "fastdds_inputs.json";
  for (const std::string& f : {sim_log, listen_out, publish_out, inputs_file}) {
    std::remove(f.c_str());
  }

  // The node waits up to 2 s for objects and visibility of an ego state's stamp: the Fast DDS
  // program's samples come from three writers, in no order.
  testing::ChildProcess node(
      with_overrides({DTMPC_EXE, "node", "phantom_cleared", "--domain", d, "--run-for", "1200",
                      "--frame-id", kFrame, "--sync-window", "2.0", "--ros-distro", "jazzy"}),
      dir + "fastdds_node.out");
  testing::ChildProcess listen({DTMPC_FASTDDS_PEER, "listen", d, DTMPC_FASTDDS_PROFILE, listen_out},
                               dir + "fastdds_listen.out");
  ASSERT_TRUE(node.started() && listen.started());
  ASSERT_TRUE(
      testing::wait_for([&] { return output_has(listen, "READY"); }, std::chrono::seconds(120)))
      << "the Fast DDS program did not match the node's writers:\n"
      << listen.output() << "\nnode:\n"
      << node.output();

  // (a) The lockstep run, watched by Fast DDS.
  testing::ChildProcess sim(
      with_overrides({DTMPC_EXE, "sim", "--dds", "phantom_cleared", "--domain", d, "--out", sim_log,
                      "--frame-id", kFrame, "--wait-for-node", "120", "--ros-distro", "jazzy"}),
      dir + "fastdds_sim.out");
  ASSERT_EQ(sim.wait(std::chrono::minutes(15)), 0) << sim.output() << "\nnode:\n" << node.output();
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the node's last samples on their way
  EXPECT_EQ(listen.stop(), 0) << listen.output();
  json log = read_json(sim_log);  // (not const: a missing key reads as null)
  json seen = read_json(listen_out);
  ASSERT_TRUE(log.contains("steps")) << sim.output();
  ASSERT_TRUE(seen.contains("plans")) << listen.output();
  const json& steps = log["steps"];
  ASSERT_GE(steps.size(), 10u);  // phantom_cleared: 2 s of replans every 0.2 s

  // Every replan, decoded by Fast DDS, equals the log's record of it.
  for (const json& step : steps) {
    const double t = step["t_s"].get<double>();
    const json plan = plan_at(seen["plans"], t);
    ASSERT_FALSE(plan.is_null()) << "Fast DDS received no plan for t = " << t;
    std::string diff;
    compare(plan, step, "", &diff);
    EXPECT_TRUE(diff.empty()) << "replan t = " << t << ":\n" << diff;
  }

  // Paths and markers draw the branches and the Z-plan of each replan (the branch writers are
  // created with the first plan, so that one's paths may precede their discovery).
  int branch_paths = 0, marker_arrays = 0;
  for (const json& step : steps) {
    const double t = step["t_s"].get<double>();
    const json& branches = step["plan"]["branches"];
    for (size_t m = 0; m < branches.size(); ++m) {
      const std::string topic = "rt/dtmpc/paths/branch_" + std::to_string(m);
      for (const json& path : seen["paths"].value(topic, json::array())) {
        if (std::abs(path["stamp"].get<double>() - t) > 1e-6) continue;
        ++branch_paths;
        EXPECT_EQ(path["frame_id"], kFrame);
        const json& states = branches[m]["states"];
        ASSERT_EQ(path["poses"].size(), states.size()) << topic << " t = " << t;
        for (size_t i = 0; i < states.size(); ++i) {
          const json& pose = path["poses"][i];  // stamp, frame, x, y, z, qx, qy, qz, qw
          EXPECT_EQ(log_number(pose[2].get<double>()), states[i][0]) << topic << " " << i;
          EXPECT_EQ(log_number(pose[3].get<double>()), states[i][1]) << topic << " " << i;
          const double yaw = 2.0 * std::atan2(pose[7].get<double>(), pose[8].get<double>());
          EXPECT_NEAR(std::remainder(yaw - states[i][2].get<double>(), 2 * M_PI), 0.0, 1e-5);
        }
        break;
      }
    }
    for (const json& markers : seen["markers"]) {
      if (markers.empty() || std::abs(markers[0]["stamp"].get<double>() - t) > 1e-6) continue;
      ++marker_arrays;
      EXPECT_EQ(markers[0]["action"], 3) << "DELETEALL first";
      std::map<std::string, int> per_ns;
      for (const json& mk : markers) {
        EXPECT_EQ(mk["frame_id"], kFrame);
        ++per_ns[mk["ns"].get<std::string>()];
        if (mk["ns"] == "branches") {
          const json& states = branches[mk["id"].get<size_t>()]["states"];
          ASSERT_EQ(mk["points"].size(), states.size());
          for (size_t i = 0; i < states.size(); ++i) {
            EXPECT_EQ(log_number(mk["points"][i][0].get<double>()), states[i][0]);
          }
        }
        if (mk["ns"] == "labels") {
          const json& b = branches[mk["id"].get<size_t>()];
          char text[128];
          std::snprintf(text, sizeof text, "%s w=%.2f", b["maneuver"].get<std::string>().c_str(),
                        b["weight"].get<double>());
          EXPECT_EQ(mk["text"], text);
        }
      }
      EXPECT_EQ(per_ns["ego"], 3);
      EXPECT_EQ(per_ns["branches"], static_cast<int>(branches.size()));
      EXPECT_EQ(per_ns["objects"], static_cast<int>(step["predictions"].size()));
      break;
    }
  }
  int expected_paths = 0;
  for (const json& s : steps) expected_paths += static_cast<int>(s["plan"]["branches"].size());
  EXPECT_GE(branch_paths, expected_paths - 4) << "branch paths received of " << expected_paths;
  EXPECT_EQ(marker_arrays, static_cast<int>(steps.size()));

  // /diagnostics: STALE until the inputs come, no frame (ROS convention), the replan count.
  ASSERT_FALSE(seen["diagnostics"].empty());
  const json& first = seen["diagnostics"][0];
  EXPECT_EQ(first["frame_id"], "");
  ASSERT_EQ(first["status"].size(), 2u);
  EXPECT_EQ(first["status"][0]["name"], "dtmpc_node: inputs");
  EXPECT_EQ(first["status"][0]["level"], 3);
  EXPECT_EQ(first["status"][0]["message"],
            "waiting for inputs: no ego state, object list, visibility received yet");
  EXPECT_EQ(first["status"][1]["name"], "dtmpc_node: planner");
  EXPECT_EQ(first["status"][1]["level"], 3);
  bool counted = false;
  for (const json& diag : seen["diagnostics"]) {
    for (const json& st : diag["status"]) {
      counted = counted || (st.value("name", "") == "dtmpc_node: planner" &&
                            st["values"].value("replans", "") == std::to_string(steps.size()));
    }
  }
  EXPECT_TRUE(counted) << "no /diagnostics reported " << steps.size() << " replans";

  // Discovery as Fast DDS saw it: ROS 2 names, QoS, XCDR1, type hashes.
  const json& endpoints = seen["endpoints"];
  const std::string node_id = participant_with(endpoints, "writer", "rt/dtmpc/plan");
  const std::string sim_id = participant_with(endpoints, "reader", "rt/dtmpc/plan");
  ASSERT_FALSE(node_id.empty()) << endpoints.dump(1);
  ASSERT_FALSE(sim_id.empty()) << endpoints.dump(1);
  struct Expected {
    const char* kind;
    const char* type;
    std::vector<std::string> qos;  // one "reliability/durability" per endpoint
  };
  const std::map<std::string, Expected> node_endpoints = {
      {"rt/dtmpc/plan", {"writer", "dtmpc_msgs::msg::dds_::Plan_", {"reliable/volatile"}}},
      {"rt/dtmpc/paths/z_plan", {"writer", "nav_msgs::msg::dds_::Path_", {"reliable/volatile"}}},
      {"rt/dtmpc/paths/branch_0", {"writer", "nav_msgs::msg::dds_::Path_", {"reliable/volatile"}}},
      {"rt/dtmpc/markers",
       {"writer", "visualization_msgs::msg::dds_::MarkerArray_", {"reliable/volatile"}}},
      {"rt/diagnostics",
       {"writer", "diagnostic_msgs::msg::dds_::DiagnosticArray_", {"reliable/volatile"}}},
      {"ros_discovery_info",
       {"writer",
        "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_",
        {"reliable/transient_local"}}},
      {"rt/dtmpc/odom", {"reader", "nav_msgs::msg::dds_::Odometry_", {"best_effort/volatile"}}},
      {"rt/dtmpc/ego_state",
       {"reader",
        "dtmpc_msgs::msg::dds_::EgoState_",
        {"best_effort/volatile", "reliable/volatile"}}},
      {"rt/dtmpc/objects",
       {"reader",
        "dtmpc_msgs::msg::dds_::ObjectList_",
        {"best_effort/volatile", "reliable/volatile"}}},
      {"rt/dtmpc/visibility",
       {"reader",
        "dtmpc_msgs::msg::dds_::Visibility_",
        {"best_effort/volatile", "reliable/volatile"}}},
      {"rt/dtmpc/routes",
       {"reader", "dtmpc_msgs::msg::dds_::RouteArray_", {"reliable/transient_local"}}},
      {"rt/dtmpc/weights_override",
       {"reader", "dtmpc_msgs::msg::dds_::ManeuverWeights_", {"reliable/volatile"}}},
  };
  const auto found = endpoints_of(endpoints, node_id);
  for (const auto& [topic, want] : node_endpoints) {
    SCOPED_TRACE(topic);
    std::multiset<std::string> qos;
    const auto [begin, end] = found.equal_range(topic);
    for (auto it = begin; it != end; ++it) {
      const json& e = it->second;
      EXPECT_EQ(e["kind"], want.kind);
      EXPECT_EQ(e["type"], want.type);
      qos.insert(e["reliability"].get<std::string>() + "/" + e["durability"].get<std::string>());
      // XCDR1 only: Cyclone sends no representation for its default, XCDR1.
      EXPECT_TRUE(e["representation"] == json::array() || e["representation"] == json::array({0}))
          << e["representation"];
      const std::string ud = e["user_data"];
      EXPECT_EQ(ud.rfind("typehash=RIHS01_", 0), 0u) << ud;
      EXPECT_EQ(ud.size(), std::string("typehash=RIHS01_;").size() + 64) << ud;
      if (want.type == std::string("nav_msgs::msg::dds_::Path_")) {
        EXPECT_EQ(ud, kPathHash);
      }
    }
    EXPECT_EQ(qos, std::multiset<std::string>(want.qos.begin(), want.qos.end()));
  }
  for (const auto& [topic, e] : found) {  // nothing of dtmpc's that ROS tools would not show
    EXPECT_TRUE(topic.rfind("rt/", 0) == 0 || topic == "ros_discovery_info") << topic;
  }
  EXPECT_EQ(seen["participants"][node_id]["user_data"], "enclave=/;");
  expect_graph(seen, node_id, "dtmpc_node");
  // The lockstep sim lives a few seconds: Fast DDS 2.9 always learns it, but the sim does not
  // always learn Fast DDS's reader of ros_discovery_info before it leaves (then no sample can
  // reach it); when it did, its graph is checked like the node's.
  if (seen["graph"].contains(sim_id)) expect_graph(seen, sim_id, "dtmpc_sim");
  // Every sample was classic CDR, little-endian (XCDR1: encapsulation 0x0001).
  ASSERT_FALSE(seen["encapsulations"].empty());
  for (const auto& [type, ids] : seen["encapsulations"].items()) {
    EXPECT_EQ(ids, json::array({1})) << type;
  }

  // (b) Fast DDS publishes; the node plans from it. The simulator's first perception at full
  // precision (its log record is rounded), the second as logged.
  const Scenario scenario = load_scenario("phantom_cleared", kOverrides);
  const Perception perception0 = testing::first_perception(scenario);
  const json t0 = to_json(perception0);
  {
    std::string diff;  // the perception computed here is the simulator's first one
    json rounded = t0;
    const std::function<void(json&)> round = [&](json& j) {
      if (j.is_number_float()) j = log_number(j.get<double>());
      if (j.is_structured()) {
        for (auto& v : j) round(v);
      }
    };
    round(rounded);
    json logged = steps[0]["perception"];
    logged["ego"].erase("s_m");
    compare(rounded, logged, "perception", &diff);
    ASSERT_TRUE(diff.empty()) << diff;
  }
  {
    std::ofstream out(inputs_file);
    out << json{{"t0", t0}, {"t1", steps[1]["perception"]}}.dump(1);
  }
  testing::ChildProcess publish(
      {DTMPC_FASTDDS_PEER, "publish", d, DTMPC_FASTDDS_PROFILE, inputs_file, publish_out},
      dir + "fastdds_publish.out");
  EXPECT_EQ(publish.wait(std::chrono::minutes(16)), 0) << publish.output() << "\nnode:\n"
                                                       << node.output();
  json answered = read_json(publish_out);
  ASSERT_TRUE(answered.contains("steps")) << publish.output();
  EXPECT_EQ(answered["steps"]["result"], "ok") << publish.output() << "\nnode:\n" << node.output();

  // The plan for the Fast DDS perception at t = 0 (reliable odometry; the stamps restarted, so
  // the node started over) is the plan of a fresh planner for that perception.
  const json p0 = plan_at(answered["plans"], 0.0);
  ASSERT_FALSE(p0.is_null());
  EXPECT_TRUE(p0["accepted"].get<bool>()) << p0.value("note", "");
  const json& e0 = t0["ego"];
  EXPECT_EQ(p0["ego_measured"][0], e0["x_m"]);
  EXPECT_EQ(p0["ego_measured"][1], e0["y_m"]);
  EXPECT_NEAR(p0["ego_measured"][2].get<double>(), e0["psi_rad"].get<double>(), 1e-12);
  EXPECT_EQ(p0["ego_measured"][3], e0["v_mps"]);
  const PlannerStep reference = fresh_replan(scenario, perception0);
  const json ref = plan_record_to_json(reference, make_replan_record(reference, 0, scenario.config),
                                       scenario.config);
  for (const char* key : {"accepted", "ego_measured", "pinned_inputs", "weights", "decision"}) {
    expect_close(p0[key], ref[key], key);
  }
  expect_close(p0["plan"]["branches"], ref["plan"]["branches"], "plan.branches");
  for (const char* key : {"start_index", "start_s_m", "stop_s_m", "stop_sigma_m", "path"}) {
    expect_close(p0["z_plan"][key], ref["z_plan"][key], std::string("z_plan.") + key);
  }
  std::set<std::string> ids0;
  for (const json& o : t0["objects"]) ids0.insert(o["id"].get<std::string>());
  std::set<std::string> predicted0;
  for (const json& o : p0["predictions"]) predicted0.insert(o["id"].get<std::string>());
  EXPECT_EQ(predicted0, ids0);

  // The best-effort writer's odometry was planned from.
  ASSERT_TRUE(answered["steps"].contains("best_effort_t_s"));
  const json p1 =
      plan_at(answered["plans"], answered["steps"]["best_effort_t_s"].get<double>(), true);
  ASSERT_FALSE(p1.is_null());
  EXPECT_TRUE(p1["accepted"].get<bool>()) << p1.value("note", "");
  const json& e1 = steps[1]["perception"]["ego"];
  EXPECT_EQ(p1["ego_measured"][0], e1["x_m"]);
  EXPECT_EQ(p1["ego_measured"][1], e1["y_m"]);
  EXPECT_EQ(p1["ego_measured"][3], e1["v_mps"]);

  // The NaN position, refused naming the field.
  bool refused = false;
  for (const json& diag : answered["diagnostics"]) {
    for (const json& s : diag["status"]) {
      refused = refused || s["values"].value("last_rejection", "") ==
                               "/dtmpc/odom: pose.pose.position.x must be finite, got nan";
    }
  }
  EXPECT_TRUE(refused);
  EXPECT_FALSE(node.wait(std::chrono::milliseconds(0))) << "the node died:\n" << node.output();
  EXPECT_EQ(node.stop(), 0) << node.output();
}

}  // namespace
}  // namespace dtmpc::dds
