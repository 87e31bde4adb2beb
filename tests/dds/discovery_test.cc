// Discovery as a ROS 2 tool sees it: a `dtmpc node` process, and a separate participant that reads
// Cyclone's built-in DCPSPublication / DCPSSubscription / DCPSParticipant topics the way
// `ros2 topic list -t` / `ros2 topic info -v` do through rmw_cyclonedds_cpp, and the graph topic
// ros_discovery_info the way `ros2 node list` does. Every dtmpc topic must be "rt/<ROS name>"
// with the type name ROS maps back ("pkg::msg::dds_::Name_"), QoS a ROS 2 endpoint with defaults
// matches (reliable outputs; best-effort readers of the measurements beside reliable ones; the
// map transient-local; XCDR1), the type hash in the user data; the graph information names the
// node and lists exactly its endpoints, in the layout of the distribution asked for; and the
// first /diagnostics are STALE while no input has come.

#include <cstring>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "dtmpc/dds/entities.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/ros_graph.h"
#include "dtmpc/dds/type_hash.h"
#include "dtmpc/dds/types.h"

#include "dds/child_process.h"
#include "dds/dds_test_util.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"
#include "rmw_dds_common_humble/msg/ParticipantEntitiesInfo.h"

namespace dtmpc::dds {

using JazzyInfo = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;
using HumbleInfo = rmw_dds_common_humble_msg_dds__ParticipantEntitiesInfo_;
template <>
struct TypeDescriptor<JazzyInfo> {
  static const dds_topic_descriptor_t* get() {
    return participant_entities_info_descriptor(RosGraphLayout::kJazzy);
  }
};
template <>
struct TypeDescriptor<HumbleInfo> {
  static const dds_topic_descriptor_t* get() {
    return participant_entities_info_descriptor(RosGraphLayout::kHumble);
  }
};

namespace {

/// nav_msgs/msg/Path's RIHS01 hash as rosidl computes it (type_hash_test.cc has its source).
constexpr const char* kPathHash =
    "RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b";

std::string hex(const uint8_t* p, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

struct Endpoint {
  std::string guid;
  std::string type;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_history_kind_t history = DDS_HISTORY_KEEP_ALL;
  int32_t depth = 0;
  std::vector<dds_data_representation_id_t> representation;
  std::string user_data;
  dds_guid_t participant{};
};

/// Every endpoint of another participant on `builtin` (DCPSPublication or DCPSSubscription), by
/// topic name (a topic may have several).
std::multimap<std::string, Endpoint> endpoints(dds_entity_t reader) {
  std::multimap<std::string, Endpoint> out;
  for (;;) {
    void* samples[32] = {};
    dds_sample_info_t infos[32];
    const dds_return_t n = check(dds_read(reader, samples, infos, 32, 32), "dds_read");
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      Endpoint ep;
      ep.guid = hex(e->key.v, 16);
      ep.type = e->type_name;
      ep.participant = e->participant_key;
      dds_duration_t blocking;
      dds_qget_reliability(e->qos, &ep.reliability, &blocking);
      dds_qget_durability(e->qos, &ep.durability);
      dds_qget_history(e->qos, &ep.history, &ep.depth);
      uint32_t count = 0;
      dds_data_representation_id_t* values = nullptr;
      if (dds_qget_data_representation(e->qos, &count, &values)) {
        ep.representation.assign(values, values + count);
        dds_free(values);
      }
      void* ud = nullptr;
      size_t size = 0;
      if (dds_qget_userdata(e->qos, &ud, &size)) {
        ep.user_data.assign(static_cast<const char*>(ud), size);
        dds_free(ud);
      }
      out.emplace(e->topic_name, ep);
    }
    check(dds_return_loan(reader, samples, n), "dds_return_loan");
    if (n < 32) return out;
  }
}

/// A `dtmpc node` and a participant watching discovery.
struct Watcher {
  explicit Watcher(int domain)
      : participant(make_participant(domain)),
        pubs(dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr,
                               nullptr),
             "dds_create_reader(DCPSPublication)"),
        subs(dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr,
                               nullptr),
             "dds_create_reader(DCPSSubscription)"),
        parts(dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr,
                                nullptr),
              "dds_create_reader(DCPSParticipant)") {}
  Entity participant, pubs, subs, parts;
  std::multimap<std::string, Endpoint> w, r;

  /// Waits until every topic of `published` and `subscribed` has its endpoints (`count` each).
  bool wait_for(const std::map<std::string, int>& published,
                const std::map<std::string, int>& subscribed) {
    return testing::wait_for(
        [&] {
          w = endpoints(pubs.get());
          r = endpoints(subs.get());
          for (const auto& [topic, n] : published) {
            if (static_cast<int>(w.count(topic)) < n) return false;
          }
          for (const auto& [topic, n] : subscribed) {
            if (static_cast<int>(r.count(topic)) < n) return false;
          }
          return true;
        },
        std::chrono::seconds(30));
  }
};

/// The gid (hex) of the ParticipantEntitiesInfo of `Info`'s layout whose gid starts with
/// `participant`, with its one node's name, namespace and endpoints; nullopt if none comes.
template <class Info>
std::optional<std::string> read_graph(dds_entity_t domain_participant,
                                      const dds_guid_t& participant, std::string* name,
                                      std::string* ns, std::set<std::string>* readers,
                                      std::set<std::string>* writers) {
  // Transient-local: the node's last sample comes to a reader that joins late.
  Reader<Info> reader(domain_participant, "ros_discovery_info",
                      ros_qos(Durability::kTransientLocal).get());
  std::optional<std::string> found;
  testing::wait_for(
      [&] {
        reader.take_all([&](const Info& info, const dds_sample_info_t&) {
          if (std::memcmp(info.gid.data, participant.v, 16) != 0) return;
          if (info.node_entities_info_seq._length != 1) return;
          const auto& node = info.node_entities_info_seq._buffer[0];
          *name = node.node_name;
          *ns = node.node_namespace;
          readers->clear();
          writers->clear();
          for (uint32_t i = 0; i < node.reader_gid_seq._length; ++i) {
            const auto& g = node.reader_gid_seq._buffer[i];
            readers->insert(hex(g.data, sizeof g.data));
          }
          for (uint32_t i = 0; i < node.writer_gid_seq._length; ++i) {
            const auto& g = node.writer_gid_seq._buffer[i];
            writers->insert(hex(g.data, sizeof g.data));
          }
          found = hex(info.gid.data, sizeof info.gid.data);
        });
        return found.has_value();
      },
      std::chrono::seconds(30));
  return found;
}

/// The set of the GUIDs (hex, padded to `bytes`) of `endpoints` but ros_discovery_info's.
std::set<std::string> guids(const std::multimap<std::string, Endpoint>& endpoints, size_t bytes) {
  std::set<std::string> out;
  for (const auto& [topic, e] : endpoints) {
    if (topic != "ros_discovery_info") out.insert(e.guid + std::string(2 * (bytes - 16), '0'));
  }
  return out;
}

TEST(Ros2Discovery, TopicAndTypeNamesQosTypeHashesAndGraphAsRos2ToolsSeeThem) {
  testing::use_loopback_config();
  const int domain = 110;
  const std::string dir = testing::scratch_dir();
  // The layout asked for explicitly: a ROS 2 shell's ROS_DISTRO would choose otherwise.
  testing::ChildProcess node({DTMPC_EXE, "node", "phantom_cleared", "--domain",
                              std::to_string(domain), "--run-for", "120", "--ros-distro", "jazzy"},
                             dir + "/discovery_node.out");
  ASSERT_TRUE(node.started());
  Watcher watch(domain);
  Reader<msg::DiagnosticArray> diagnostics(watch.participant.get(), ros_topic("/diagnostics"),
                                           ros_qos().get());

  const std::map<std::string, std::string> published = {
      {"rt/dtmpc/plan", "dtmpc_msgs::msg::dds_::Plan_"},
      {"rt/dtmpc/paths/z_plan", "nav_msgs::msg::dds_::Path_"},
      {"rt/dtmpc/markers", "visualization_msgs::msg::dds_::MarkerArray_"},
      {"rt/diagnostics", "diagnostic_msgs::msg::dds_::DiagnosticArray_"},
      {"ros_discovery_info", "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"}};
  // Per topic, the readers' reliability: measurements from any publisher (a best-effort reader)
  // and the resends of reliable ones (a reliable reader); odometry best-effort only.
  const std::map<std::string, std::pair<std::string, std::multiset<dds_reliability_kind_t>>>
      subscribed = {
          {"rt/dtmpc/ego_state",
           {"dtmpc_msgs::msg::dds_::EgoState_",
            {DDS_RELIABILITY_BEST_EFFORT, DDS_RELIABILITY_RELIABLE}}},
          {"rt/dtmpc/odom", {"nav_msgs::msg::dds_::Odometry_", {DDS_RELIABILITY_BEST_EFFORT}}},
          {"rt/dtmpc/objects",
           {"dtmpc_msgs::msg::dds_::ObjectList_",
            {DDS_RELIABILITY_BEST_EFFORT, DDS_RELIABILITY_RELIABLE}}},
          {"rt/dtmpc/visibility",
           {"dtmpc_msgs::msg::dds_::Visibility_",
            {DDS_RELIABILITY_BEST_EFFORT, DDS_RELIABILITY_RELIABLE}}},
          {"rt/dtmpc/routes", {"dtmpc_msgs::msg::dds_::RouteArray_", {DDS_RELIABILITY_RELIABLE}}},
          {"rt/dtmpc/weights_override",
           {"dtmpc_msgs::msg::dds_::ManeuverWeights_", {DDS_RELIABILITY_RELIABLE}}}};
  std::map<std::string, int> want_pub, want_sub;
  for (const auto& [topic, type] : published) want_pub[topic] = 1;
  for (const auto& [topic, spec] : subscribed)
    want_sub[topic] = static_cast<int>(spec.second.size());
  ASSERT_TRUE(watch.wait_for(want_pub, want_sub)) << node.output();

  // Types, QoS, XCDR1 and the type hash of every endpoint.
  const auto expect_endpoint = [](const std::string& topic, const Endpoint& e,
                                  const std::string& type) {
    SCOPED_TRACE(topic);
    EXPECT_EQ(e.type, type);
    EXPECT_EQ(e.history, DDS_HISTORY_KEEP_LAST);
    const bool latched = topic == "rt/dtmpc/routes" || topic == "ros_discovery_info";
    EXPECT_EQ(e.durability, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    EXPECT_EQ(e.depth, latched ? 1 : 10);
    ASSERT_EQ(e.representation.size(), 1u);
    EXPECT_EQ(e.representation[0], DDS_DATA_REPRESENTATION_XCDR1);
    const char* hash = known_type_hash(type);
    ASSERT_NE(hash, nullptr);
    EXPECT_EQ(e.user_data, std::string("typehash=") + hash + ";");
    if (type == "nav_msgs::msg::dds_::Path_") {
      EXPECT_EQ(e.user_data, std::string("typehash=") + kPathHash + ";");
    }
  };
  for (const auto& [topic, type] : published) {
    ASSERT_EQ(watch.w.count(topic), 1u) << topic;
    const Endpoint& e = watch.w.find(topic)->second;
    expect_endpoint(topic, e, type);
    EXPECT_EQ(e.reliability, DDS_RELIABILITY_RELIABLE) << topic;
  }
  for (const auto& [topic, spec] : subscribed) {
    std::multiset<dds_reliability_kind_t> reliability;
    const auto [begin, end] = watch.r.equal_range(topic);
    for (auto it = begin; it != end; ++it) {
      expect_endpoint(topic, it->second, spec.first);
      reliability.insert(it->second.reliability);
    }
    EXPECT_EQ(reliability, spec.second) << topic;
  }
  // Nothing of the node's without the rt/ prefix: every topic is visible to ROS tools.
  const dds_guid_t node_guid = watch.w.find("rt/dtmpc/plan")->second.participant;
  for (const auto* m : {&watch.w, &watch.r}) {
    for (const auto& [topic, e] : *m) {
      if (std::memcmp(&e.participant, &node_guid, sizeof node_guid) != 0) continue;
      EXPECT_TRUE(topic.rfind("rt/", 0) == 0 || topic == "ros_discovery_info") << topic;
    }
  }

  // The node's participant carries the user data of a ROS 2 node.
  bool enclave = false;
  testing::wait_for([&] {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = check(dds_read(watch.parts.get(), samples, infos, 16, 16), "dds_read");
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      if (!infos[i].valid_data || std::memcmp(&p->key, &node_guid, sizeof node_guid) != 0) {
        continue;
      }
      void* data = nullptr;
      size_t size = 0;
      if (dds_qget_userdata(p->qos, &data, &size)) {
        enclave = std::string(static_cast<const char*>(data), size) == "enclave=/;";
        dds_free(data);
      }
    }
    check(dds_return_loan(watch.parts.get(), samples, n), "dds_return_loan");
    return enclave;
  });
  EXPECT_TRUE(enclave);

  // ros_discovery_info (Iron and later: 16-byte gids): the node "/dtmpc_node" with exactly the
  // endpoints discovery shows (the branch paths come with the first plan; none here).
  std::string name, ns;
  std::set<std::string> readers, writers;
  const auto graph =
      read_graph<JazzyInfo>(watch.participant.get(), node_guid, &name, &ns, &readers, &writers);
  ASSERT_TRUE(graph) << node.output();
  EXPECT_EQ(*graph, hex(node_guid.v, 16));
  EXPECT_EQ(name, "dtmpc_node");
  EXPECT_EQ(ns, "/");
  std::multimap<std::string, Endpoint> node_w, node_r;
  for (const auto& [topic, e] : watch.w) {
    if (std::memcmp(&e.participant, &node_guid, 16) == 0) node_w.emplace(topic, e);
  }
  for (const auto& [topic, e] : watch.r) {
    if (std::memcmp(&e.participant, &node_guid, 16) == 0) node_r.emplace(topic, e);
  }
  EXPECT_EQ(readers, guids(node_r, 16));
  EXPECT_EQ(writers, guids(node_w, 16));
  EXPECT_EQ(readers.size(), 9u);
  EXPECT_EQ(writers.size(), 4u);

  // /diagnostics before any input: STALE, saying what is missing.
  bool stale = false;
  testing::wait_for(
      [&] {
        diagnostics.take_all([&](const msg::DiagnosticArray& d, const dds_sample_info_t&) {
          if (d.status._length != 2) return;
          const auto& in = d.status._buffer[0];
          const auto& planner = d.status._buffer[1];
          stale = in.level == 3 &&
                  std::string(in.message) ==
                      "waiting for inputs: no ego state, object list, visibility received yet" &&
                  std::string(in.name) == "dtmpc_node: inputs" && planner.level == 3 &&
                  std::string(planner.message) == "no plan yet" &&
                  std::string(d.header.frame_id).empty();
        });
        return stale;
      },
      std::chrono::seconds(30));
  EXPECT_TRUE(stale);
  EXPECT_EQ(node.stop(), 0) << node.output();
}

TEST(Ros2Discovery, HumbleGraphLayoutAndTheNodeNameAsGiven) {
  testing::use_loopback_config();
  const int domain = 111;
  const std::string dir = testing::scratch_dir();
  testing::ChildProcess node(
      {DTMPC_EXE, "node", "phantom_cleared", "--domain", std::to_string(domain), "--run-for", "120",
       "--ros-distro", "humble", "--node-name", "planner", "--namespace", "/vehicle"},
      dir + "/discovery_humble_node.out");
  ASSERT_TRUE(node.started());
  Watcher watch(domain);
  ASSERT_TRUE(watch.wait_for({{"rt/dtmpc/plan", 1}, {"ros_discovery_info", 1}},
                             {{"rt/dtmpc/weights_override", 1}}))
      << node.output();
  const Endpoint& info = watch.w.find("ros_discovery_info")->second;
  EXPECT_EQ(info.type, "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  EXPECT_EQ(info.user_data, "");  // Humble has no type hashes
  const dds_guid_t node_guid = watch.w.find("rt/dtmpc/plan")->second.participant;
  std::string name, ns;
  std::set<std::string> readers, writers;
  const auto graph =
      read_graph<HumbleInfo>(watch.participant.get(), node_guid, &name, &ns, &readers, &writers);
  ASSERT_TRUE(graph) << node.output();
  // Humble's gid: the 16-byte GUID, then 8 zero bytes.
  EXPECT_EQ(*graph, hex(node_guid.v, 16) + "0000000000000000");
  EXPECT_EQ(name, "planner");
  EXPECT_EQ(ns, "/vehicle");
  std::multimap<std::string, Endpoint> node_w;
  for (const auto& [topic, e] : watch.w) {
    if (std::memcmp(&e.participant, &node_guid, 16) == 0) node_w.emplace(topic, e);
  }
  EXPECT_EQ(writers, guids(node_w, 24));
  EXPECT_EQ(readers.size(), 9u);
  EXPECT_EQ(node.stop(), 0) << node.output();

  // A distribution dtmpc does not know is a usage error naming it.
  testing::ChildProcess bad({DTMPC_EXE, "node", "phantom_cleared", "--ros-distro", "noetic"},
                            dir + "/discovery_bad_distro.out");
  EXPECT_EQ(bad.wait(std::chrono::seconds(60)), 2);
  EXPECT_NE(bad.output().find("--ros-distro: unknown ROS 2 distribution 'noetic'"),
            std::string::npos)
      << bad.output();
  // So is one of ROS_DISTRO, the default (a ROS 1 shell), naming the variable.
  setenv("ROS_DISTRO", "noetic", /*overwrite=*/1);
  testing::ChildProcess env({DTMPC_EXE, "node", "phantom_cleared"},
                            dir + "/discovery_bad_env_distro.out");
  unsetenv("ROS_DISTRO");
  EXPECT_EQ(env.wait(std::chrono::seconds(60)), 2);
  EXPECT_NE(env.output().find("ROS_DISTRO: unknown ROS 2 distribution 'noetic'"), std::string::npos)
      << env.output();
}

}  // namespace
}  // namespace dtmpc::dds
