// Discovery as a ROS 2 tool sees it: a `dtmpc node` process, and a separate participant that reads
// Cyclone's built-in DCPSPublication / DCPSSubscription / DCPSParticipant topics the way
// `ros2 topic list -t` does through rmw_cyclonedds_cpp. Every dtmpc topic must be "rt/<ROS name>"
// with the type name ROS maps back ("pkg::msg::dds_::Name_"), and QoS a ROS 2 endpoint with
// defaults matches (reliable, volatile or transient-local for the map, keep last, XCDR1).

#include <cstring>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "dtmpc/dds/entities.h"

#include "dds/child_process.h"
#include "dds/dds_test_util.h"

namespace dtmpc::dds {
namespace {

struct Endpoint {
  std::string type;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_history_kind_t history = DDS_HISTORY_KEEP_ALL;
  int32_t depth = 0;
  std::vector<dds_data_representation_id_t> representation;
  dds_guid_t participant{};
};

/// Every endpoint of another participant on `builtin` (DCPSPublication or DCPSSubscription), by
/// topic name.
std::map<std::string, Endpoint> endpoints(dds_entity_t reader) {
  std::map<std::string, Endpoint> out;
  for (;;) {
    void* samples[32] = {};
    dds_sample_info_t infos[32];
    const dds_return_t n = check(dds_read(reader, samples, infos, 32, 32), "dds_read");
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      Endpoint ep;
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
      out[e->topic_name] = ep;
    }
    check(dds_return_loan(reader, samples, n), "dds_return_loan");
    if (n < 32) return out;
  }
}

TEST(Ros2Discovery, TopicAndTypeNamesAndQosAsRos2ToolsSeeThem) {
  testing::use_loopback_config();
  const int domain = 110;
  const std::string dir = testing::scratch_dir();
  testing::ChildProcess node({DTMPC_EXE, "node", "phantom_cleared", "--domain",
                              std::to_string(domain), "--run-for", "120"},
                             dir + "/discovery_node.out");
  ASSERT_TRUE(node.started());

  Entity participant = make_participant(domain);
  Entity pubs(
      dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      "dds_create_reader(DCPSPublication)");
  Entity subs(
      dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
      "dds_create_reader(DCPSSubscription)");
  Entity parts(
      dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
      "dds_create_reader(DCPSParticipant)");

  const std::map<std::string, std::string> published = {
      {"rt/dtmpc/plan", "dtmpc_msgs::msg::dds_::Plan_"},
      {"rt/dtmpc/paths/z_plan", "nav_msgs::msg::dds_::Path_"},
      {"rt/dtmpc/markers", "visualization_msgs::msg::dds_::MarkerArray_"},
      {"rt/diagnostics", "diagnostic_msgs::msg::dds_::DiagnosticArray_"}};
  const std::map<std::string, std::string> subscribed = {
      {"rt/dtmpc/ego_state", "dtmpc_msgs::msg::dds_::EgoState_"},
      {"rt/dtmpc/odom", "nav_msgs::msg::dds_::Odometry_"},
      {"rt/dtmpc/objects", "dtmpc_msgs::msg::dds_::ObjectList_"},
      {"rt/dtmpc/visibility", "dtmpc_msgs::msg::dds_::Visibility_"},
      {"rt/dtmpc/routes", "dtmpc_msgs::msg::dds_::RouteArray_"},
      {"rt/dtmpc/weights_override", "dtmpc_msgs::msg::dds_::ManeuverWeights_"}};
  std::map<std::string, Endpoint> w, r;
  const bool all = testing::wait_for(
      [&] {
        w = endpoints(pubs.get());
        r = endpoints(subs.get());
        for (const auto& [topic, type] : published) {
          if (!w.count(topic)) return false;
        }
        for (const auto& [topic, type] : subscribed) {
          if (!r.count(topic)) return false;
        }
        return true;
      },
      std::chrono::seconds(30));
  ASSERT_TRUE(all) << node.output();

  auto expect_ros_qos = [](const std::string& topic, const Endpoint& e) {
    EXPECT_EQ(e.reliability, DDS_RELIABILITY_RELIABLE) << topic;
    EXPECT_EQ(e.history, DDS_HISTORY_KEEP_LAST) << topic;
    const bool map = topic == "rt/dtmpc/routes";
    EXPECT_EQ(e.durability, map ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE)
        << topic;
    EXPECT_EQ(e.depth, map ? 1 : 10) << topic;
    ASSERT_EQ(e.representation.size(), 1u) << topic;
    EXPECT_EQ(e.representation[0], DDS_DATA_REPRESENTATION_XCDR1) << topic;
  };
  for (const auto& [topic, type] : published) {
    EXPECT_EQ(w[topic].type, type) << topic;
    expect_ros_qos(topic, w[topic]);
  }
  for (const auto& [topic, type] : subscribed) {
    EXPECT_EQ(r[topic].type, type) << topic;
    expect_ros_qos(topic, r[topic]);
  }
  // Nothing of dtmpc's without the rt/ prefix: every topic is visible to ROS tools.
  for (const auto* m : {&w, &r}) {
    for (const auto& [topic, e] : *m) {
      if (topic.find("dtmpc") != std::string::npos) {
        EXPECT_EQ(topic.rfind("rt/", 0), 0u) << topic;
      }
    }
  }

  // The node's participant carries the user data of a ROS 2 node.
  const dds_guid_t node_guid = w["rt/dtmpc/plan"].participant;
  bool enclave = false;
  testing::wait_for([&] {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = check(dds_read(parts.get(), samples, infos, 16, 16), "dds_read");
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
    check(dds_return_loan(parts.get(), samples, n), "dds_return_loan");
    return enclave;
  });
  EXPECT_TRUE(enclave);
  EXPECT_EQ(node.stop(), 0) << node.output();
}

}  // namespace
}  // namespace dtmpc::dds
