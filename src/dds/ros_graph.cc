#include "dtmpc/dds/ros_graph.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "dtmpc/dds/qos.h"

#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"
#include "rmw_dds_common_humble/msg/ParticipantEntitiesInfo.h"

namespace dtmpc::dds {
namespace {

constexpr const char* kTopic = "ros_discovery_info";  // rmw's, without the "rt/" of ROS topics
constexpr const char* kTypeName = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";

using JazzyInfo = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;
using HumbleInfo = rmw_dds_common_humble_msg_dds__ParticipantEntitiesInfo_;

/// The descriptor of Humble's layout under the type name Humble uses. The build compiles that
/// layout as the package rmw_dds_common_humble (its own module, beside Iron's); the copy keeps
/// its serialization and drops the XTypes type information, which would name that module (rmw
/// sends none: matching is by type name).
const dds_topic_descriptor_t* humble_descriptor() {
  static const dds_topic_descriptor_t d = [] {
    const dds_topic_descriptor_t& s = rmw_dds_common_humble_msg_dds__ParticipantEntitiesInfo__desc;
    return dds_topic_descriptor_t{
        s.m_size,     s.m_align,    s.m_flagset & ~static_cast<uint32_t>(DDS_TOPIC_XTYPES_METADATA),
        s.m_nkeys,    kTypeName,    s.m_keys,
        s.m_nops,     s.m_ops,      s.m_meta,
        {nullptr, 0}, {nullptr, 0}, s.restrict_data_representation};
  }();
  return &d;
}

template <class Gid>
void set_gid(Gid& out, const dds_guid_t& guid) {
  static_assert(sizeof out.data >= sizeof guid.v);
  std::memset(out.data, 0, sizeof out.data);
  std::memcpy(out.data, guid.v, sizeof guid.v);
}

template <class Seq>
void set_gids(Seq& seq, const std::vector<dds_guid_t>& guids) {
  using E = std::remove_pointer_t<decltype(Seq::_buffer)>;
  seq._maximum = seq._length = static_cast<uint32_t>(guids.size());
  seq._release = true;
  seq._buffer = guids.empty() ? nullptr : static_cast<E*>(dds_alloc(guids.size() * sizeof(E)));
  for (size_t i = 0; i < guids.size(); ++i) set_gid(seq._buffer[i], guids[i]);
}

/// Fills and writes one ParticipantEntitiesInfo of either layout (the same fields).
template <class Info>
void write_info(dds_entity_t writer, const dds_topic_descriptor_t* type, const dds_guid_t& gid,
                const std::string& name, const std::string& ns,
                const std::vector<dds_guid_t>& readers, const std::vector<dds_guid_t>& writers) {
  Info info;
  std::memset(&info, 0, sizeof info);
  struct Free {
    Info* info;
    const dds_topic_descriptor_t* type;
    ~Free() { dds_sample_free(info, type, DDS_FREE_CONTENTS); }
  } free_contents{&info, type};
  set_gid(info.gid, gid);
  using Node = std::remove_pointer_t<decltype(info.node_entities_info_seq._buffer)>;
  info.node_entities_info_seq._maximum = info.node_entities_info_seq._length = 1;
  info.node_entities_info_seq._release = true;
  info.node_entities_info_seq._buffer = static_cast<Node*>(dds_alloc(sizeof(Node)));
  Node& node = info.node_entities_info_seq._buffer[0];
  std::memset(&node, 0, sizeof node);
  // Bounded strings (string<=256) are char arrays; check_ros_node_name() bounds the lengths.
  std::strncpy(node.node_namespace, ns.c_str(), sizeof node.node_namespace - 1);
  std::strncpy(node.node_name, name.c_str(), sizeof node.node_name - 1);
  set_gids(node.reader_gid_seq, readers);
  set_gids(node.writer_gid_seq, writers);
  check(dds_write(writer, &info), "dds_write(ros_discovery_info)");
}

bool is_name(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

dds_guid_t guid_of(dds_entity_t entity) {
  dds_guid_t g{};
  check(dds_get_guid(entity, &g), "dds_get_guid");
  return g;
}

}  // namespace

const dds_topic_descriptor_t* participant_entities_info_descriptor(RosGraphLayout layout) {
  return layout == RosGraphLayout::kHumble ? humble_descriptor()
                                           : &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc;
}

RosGraphLayout ros_graph_layout(const std::string& distro) {
  if (distro == "foxy" || distro == "galactic" || distro == "humble")
    return RosGraphLayout::kHumble;
  if (distro == "iron" || distro == "jazzy" || distro == "kilted" || distro == "rolling") {
    return RosGraphLayout::kJazzy;
  }
  throw std::invalid_argument("unknown ROS 2 distribution '" + distro +
                              "': one of humble (also foxy, galactic: 24-byte gids) or jazzy "
                              "(also iron, kilted, rolling: 16-byte gids)");
}

std::string default_ros_distro() {
  const char* env = std::getenv("ROS_DISTRO");
  return env != nullptr && env[0] != '\0' ? env : "jazzy";
}

void check_ros_node_name(const std::string& name, const std::string& ns) {
  if (!is_name(name) || name.size() > 256) {
    throw std::invalid_argument("ROS node name '" + name +
                                "' must be letters, digits and underscores, not starting with a "
                                "digit (at most 256 characters)");
  }
  bool ok = !ns.empty() && ns[0] == '/' && ns.size() <= 256;
  if (ok && ns.size() > 1) {
    size_t start = 1;
    while (ok && start <= ns.size()) {
      const size_t end = std::min(ns.find('/', start), ns.size());
      ok = is_name(ns.substr(start, end - start));
      start = end + 1;
    }
  }
  if (!ok) {
    throw std::invalid_argument("ROS namespace '" + ns +
                                "' must be \"/\" or \"/\"-separated names (letters, digits, "
                                "underscores; at most 256 characters)");
  }
}

RosGraphNode::RosGraphNode(dds_entity_t participant, const RosNodeIdentity& identity)
    : participant_(participant), name_(identity.name), ns_(identity.ns), layout_(identity.layout) {
  check_ros_node_name(name_, ns_);
  const dds_topic_descriptor_t* type = participant_entities_info_descriptor(layout_);
  topic_ = Entity(dds_create_topic(participant, type, kTopic, nullptr, nullptr),
                  "dds_create_topic(ros_discovery_info)");
  // Iron and later put the type hash on this writer too; Humble has none to give.
  QosPtr qos = ros_qos(Durability::kTransientLocal);
  if (layout_ == RosGraphLayout::kJazzy) qos = with_type_hash(qos.get(), type);
  writer_ = Entity(dds_create_writer(participant, topic_.get(), qos.get(), nullptr),
                   "dds_create_writer(ros_discovery_info)");
}

void RosGraphNode::add_reader(dds_entity_t entity) { readers_.push_back(guid_of(entity)); }
void RosGraphNode::add_writer(dds_entity_t entity) { writers_.push_back(guid_of(entity)); }

namespace {

uint32_t matched_readers_ever(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  check(dds_get_publication_matched_status(writer, &st),
        "dds_get_publication_matched_status(ros_discovery_info)");
  return st.total_count;
}

}  // namespace

bool RosGraphNode::publish_to_new_readers() {
  if (matched_readers_ever(writer_.get()) == readers_published_to_) return false;
  publish();
  return true;
}

void RosGraphNode::publish() {
  readers_published_to_ = matched_readers_ever(writer_.get());
  const dds_guid_t gid = guid_of(participant_);
  if (layout_ == RosGraphLayout::kHumble) {
    write_info<HumbleInfo>(writer_.get(), humble_descriptor(), gid, name_, ns_, readers_, writers_);
  } else {
    write_info<JazzyInfo>(writer_.get(), participant_entities_info_descriptor(layout_), gid, name_,
                          ns_, readers_, writers_);
  }
}

bool RosGraphNode::wait_for_acks(std::chrono::milliseconds timeout) {
  return dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
}

std::vector<uint8_t> RosGraphNode::gid(dds_entity_t entity, RosGraphLayout layout) {
  const dds_guid_t g = guid_of(entity);
  std::vector<uint8_t> out(layout == RosGraphLayout::kHumble ? 24 : 16, 0);
  std::memcpy(out.data(), g.v, sizeof g.v);
  return out;
}

}  // namespace dtmpc::dds
