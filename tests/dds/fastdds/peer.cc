// dds_fastdds_peer — the Fast DDS side of dds_fastdds_interop_test
// (tests/dds/fastdds_interop_test.cc): a participant of a second DDS vendor (eProsima Fast DDS 2.9,
// ROS 2's default middleware) that speaks to dtmpc the way a ROS 2 node on rmw_fastrtps_cpp would,
// with types fastddsgen generated from the test's own IDL (ros2_types.idl). It knows nothing of
// dtmpc's code: it subscribes and publishes by ROS 2 topic names ("rt/..."), ROS 2 type names and
// ROS 2 QoS, and writes what it saw as JSON for the test to check.
//
//   dds_fastdds_peer listen  DOMAIN PROFILE.xml OUT.json
//       Subscribes to /dtmpc/plan, /dtmpc/paths/*, /dtmpc/markers, /diagnostics and
//       ros_discovery_info with rclcpp's default QoS (ros_discovery_info as rmw does), prints
//       READY once the node's writers matched, and records every sample, every discovered
//       participant and endpoint (GUID, topic, type, QoS, user data) and the CDR encapsulation
//       of every sample until SIGTERM (or 900 s), then writes OUT.json.
//   dds_fastdds_peer publish DOMAIN PROFILE.xml INPUTS.json OUT.json
//       Also publishes Odometry (a reliable and a best-effort writer, like rclcpp's default and
//       SensorDataQoS publishers), an ObjectList and a Visibility (reliable) from INPUTS.json and
//       drives the node through the steps of main_publish() below; exits 0 when every step was
//       answered, 1 when one was not within its bound (900 s in all). Writes OUT.json either way.
//
// Plans are recorded in the schema of dtmpc's run log (Plan.msg is field for field the log's
// replan record), mapped here from the message layout alone; the test compares them with the
// simulator's log.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ros2_types.h"
#include "ros2_typesPubSubTypes.h"
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

std::string hex(const uint8_t* p, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

std::string guid_hex(const rtps::GUID_t& g) {
  return hex(g.guidPrefix.value, 12) + hex(g.entityId.value, 4);
}

double stamp(const builtin_interfaces::msg::dds_::Time_& t) { return t.sec() + 1e-9 * t.nanosec(); }

builtin_interfaces::msg::dds_::Time_ to_time(double t) {
  builtin_interfaces::msg::dds_::Time_ out;
  const double sec = std::floor(t);
  int64_t ns = std::llround((t - sec) * 1e9);
  int32_t s = static_cast<int32_t>(sec);
  if (ns >= 1000000000) {
    ns -= 1000000000;
    ++s;
  }
  out.sec(s);
  out.nanosec(static_cast<uint32_t>(ns));
  return out;
}

/// A number for the JSON record: NaN is null, as in dtmpc's run log.
json num(double v) { return std::isfinite(v) ? json(v) : json(); }

json rows(const std::vector<double>& v, size_t width) {
  json out = json::array();
  for (size_t i = 0; width > 0 && i + width <= v.size(); i += width) {
    json r = json::array();
    for (size_t c = 0; c < width; ++c) r.push_back(num(v[i + c]));
    out.push_back(r);
  }
  return out;
}

json named_values(const std::vector<dtmpc_msgs::msg::dds_::NamedValue_>& v) {
  json out = json::object();
  for (const auto& e : v) out[e.name()] = num(e.value());
  return out;
}

json numbers(const std::vector<double>& v) {
  json out = json::array();
  for (double x : v) out.push_back(num(x));
  return out;
}

/// The run-log record of a Plan (dtmpc_msgs/msg/Plan.msg's comments name the record's fields).
json plan_record(const dtmpc_msgs::msg::dds_::Plan_& p) {
  // The state layout names the columns: "x,y,psi,v,s" (5) or "x,y,psi,v,v_y,r,s" (7).
  const size_t nx = 1 + std::count(p.state_layout().begin(), p.state_layout().end(), ',');
  const size_t nu = 1 + std::count(p.input_layout().begin(), p.input_layout().end(), ',');
  json j;
  j["index"] = p.index();
  j["t_s"] = num(p.t_s());
  j["accepted"] = p.accepted();
  j["deadline_missed"] = p.deadline_missed();
  j["continued"] = p.continued();
  if (!p.note().empty()) j["note"] = p.note();
  j["ego_measured"] = numbers(p.ego_measured());
  j["pinned_inputs"] = rows(p.pinned_inputs(), nu);
  json branches = json::array();
  for (const auto& b : p.branches()) {
    branches.push_back({{"maneuver", b.maneuver()},
                        {"weight", num(b.weight())},
                        {"states", rows(b.states(), nx)},
                        {"inputs", rows(b.inputs(), nu)}});
  }
  j["plan"] = {{"shared_until_index", p.shared_until_index()},
               {"pinned_steps", p.pinned_steps()},
               {"state_layout", p.state_layout()},
               {"input_layout", p.input_layout()},
               {"branches", branches}};
  json path = json::array();
  for (const auto& q : p.z_plan().path()) path.push_back({num(q.x()), num(q.y())});
  j["z_plan"] = {{"start_index", p.z_plan().start_index()},
                 {"start_s_m", num(p.z_plan().start_s_m())},
                 {"start_speed_mps", num(p.z_plan().start_speed_mps())},
                 {"stop_s_m", num(p.z_plan().stop_s_m())},
                 {"stop_sigma_m", num(p.z_plan().stop_sigma_m())},
                 {"path", path}};
  j["weights"] = named_values(p.weights());
  j["decision"] = p.decision();
  json chance = json::array();
  for (const auto& c : p.chance_margins()) {
    chance.push_back(
        {{"constraint", c.constraint()}, {"index", c.index()}, {"margin_m", num(c.margin_m())}});
  }
  j["chance_margins"] = chance;
  json crc = json::array();
  for (const auto& c : p.collision_distance()) {
    crc.push_back({{"index", c.index()}, {"min_distance", num(c.min_distance())}});
  }
  j["collision_distance"] = crc;
  j["max_violation_by_family"] = named_values(p.max_violation_by_family());
  j["min_chance_margin_m"] = num(p.min_chance_margin_m());
  j["z_plan_margin_m"] = num(p.z_plan_margin_m());
  j["min_clearance_m"] = num(p.min_clearance_m());
  j["visible_until_s_m"] = num(p.visible_until_s_m());
  j["yield_stop_s_m"] = num(p.yield_stop_s_m());
  const auto& s = p.solver();
  j["solver"] = {{"name", s.name()},
                 {"status", s.status()},
                 {"raw_status", s.raw_status()},
                 {"message", s.message()},
                 {"iterations", s.iterations()},
                 {"solve_ms", num(s.solve_ms())},
                 {"setup_ms", num(s.setup_ms())},
                 {"replan_ms", num(s.replan_ms())},
                 {"time_budget_s", num(p.t_pin_s())},
                 {"iteration_budget", s.iteration_budget()},
                 {"derivative_ms", num(s.derivative_ms())},
                 {"function_ms", num(s.function_ms())},
                 {"kkt_factorizations", s.kkt_factorizations()},
                 {"kkt_solves", s.kkt_solves()},
                 {"linear_solver_ms", num(s.linear_solver_ms())},
                 {"variables", s.variables()},
                 {"constraints", s.constraints()},
                 {"objective", num(s.objective())},
                 {"max_violation", num(s.max_violation())}};
  j["t_pin_s"] = num(p.t_pin_s());
  const auto& v = p.verdict();
  j["verdict"] = {{"ok", v.ok()},
                  {"label", v.label()},
                  {"total_cost", num(v.total_cost())},
                  {"cost_by_family", named_values(v.cost_by_family())},
                  {"max_violation", num(v.max_violation())},
                  {"tolerance", num(v.tolerance())},
                  {"within_tolerance", v.within_tolerance()},
                  {"min_collision_distance", num(v.min_collision_distance())}};
  json predictions = json::array();
  for (const auto& o : p.predictions()) {
    json near = json::array(), ellipse = json::array();
    for (bool b : o.near_route()) near.push_back(b ? 1 : 0);
    for (size_t i = 0; i + 2 <= o.ellipse_m().size(); i += 2) {
      ellipse.push_back({num(o.ellipse_m()[i]), num(o.ellipse_m()[i + 1])});
    }
    predictions.push_back({{"id", o.id()},
                           {"existence_probability", num(o.existence_probability())},
                           {"length_m", num(o.length_m())},
                           {"width_m", num(o.width_m())},
                           {"x_m", numbers(o.x_m())},
                           {"y_m", numbers(o.y_m())},
                           {"heading_rad", numbers(o.heading_rad())},
                           {"s_m", numbers(o.s_m())},
                           {"d_m", numbers(o.d_m())},
                           {"sigma_lon_m", numbers(o.sigma_lon_m())},
                           {"sigma_lat_m", numbers(o.sigma_lat_m())},
                           {"near_route", near},
                           {"ellipse_m", ellipse}});
  }
  j["predictions"] = predictions;
  return j;
}

json path_record(const nav_msgs::msg::dds_::Path_& p) {
  json poses = json::array();
  for (const auto& ps : p.poses()) {
    const auto& q = ps.pose().orientation();
    poses.push_back({stamp(ps.header().stamp()), ps.header().frame_id(), ps.pose().position().x(),
                     ps.pose().position().y(), ps.pose().position().z(), q.x(), q.y(), q.z(),
                     q.w()});
  }
  return {
      {"stamp", stamp(p.header().stamp())}, {"frame_id", p.header().frame_id()}, {"poses", poses}};
}

json markers_record(const visualization_msgs::msg::dds_::MarkerArray_& a) {
  json markers = json::array();
  for (const auto& m : a.markers()) {
    json points = json::array();
    for (const auto& pt : m.points()) points.push_back({pt.x(), pt.y(), pt.z()});
    markers.push_back({{"stamp", stamp(m.header().stamp())},
                       {"frame_id", m.header().frame_id()},
                       {"ns", m.ns()},
                       {"id", m.id()},
                       {"type", m.type()},
                       {"action", m.action()},
                       {"position", {m.pose().position().x(), m.pose().position().y()}},
                       {"scale", {m.scale().x(), m.scale().y(), m.scale().z()}},
                       {"alpha", m.color().a()},
                       {"points", points},
                       {"text", m.text()}});
  }
  return markers;
}

json diagnostics_record(const diagnostic_msgs::msg::dds_::DiagnosticArray_& d) {
  json status = json::array();
  for (const auto& s : d.status()) {
    json values = json::object();
    for (const auto& kv : s.values()) values[kv.key()] = kv.value();
    status.push_back({{"level", s.level()},
                      {"name", s.name()},
                      {"message", s.message()},
                      {"hardware_id", s.hardware_id()},
                      {"values", values}});
  }
  return {{"stamp", stamp(d.header().stamp())},
          {"frame_id", d.header().frame_id()},
          {"status", status}};
}

json graph_record(const rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_& info) {
  json nodes = json::array();
  for (const auto& n : info.node_entities_info_seq()) {
    json readers = json::array(), writers = json::array();
    for (const auto& g : n.reader_gid_seq()) readers.push_back(hex(g.data().data(), 16));
    for (const auto& g : n.writer_gid_seq()) writers.push_back(hex(g.data().data(), 16));
    nodes.push_back({{"namespace", n.node_namespace().to_string()},
                     {"name", n.node_name().to_string()},
                     {"readers", readers},
                     {"writers", writers}});
  }
  return {{"gid", hex(info.gid().data().data(), 16)}, {"nodes", nodes}};
}

/// Everything the peer saw, guarded by one mutex (Fast DDS calls the listeners on its threads).
struct Record {
  std::mutex mutex;
  json participants = json::object();  // GUID -> {user_data, status}
  json endpoints = json::object();     // GUID -> {kind, topic, type, reliability, ...}
  json graph = json::object();         // participant gid -> its latest ParticipantEntitiesInfo
  json plans = json::array();
  json paths = json::object();  // topic -> [path records]
  json markers = json::array();
  json diagnostics = json::array();
  std::map<std::string, std::set<int>> encapsulations;  // type -> encapsulation ids seen
  json steps = json::object();                          // publish: the steps done, and "result"

  json to_json() {
    std::lock_guard<std::mutex> lock(mutex);
    json enc = json::object();
    for (const auto& [type, ids] : encapsulations) enc[type] = ids;
    return {{"participants", participants},
            {"endpoints", endpoints},
            {"graph", graph},
            {"plans", plans},
            {"paths", paths},
            {"markers", markers},
            {"diagnostics", diagnostics},
            {"encapsulations", enc},
            {"steps", steps}};
  }
};

Record g_record;

/// A generated type that notes the encapsulation (the first two bytes of the payload: 0x0001 is
/// CDR little-endian, XCDR1's PLAIN_CDR) of every sample it deserializes.
template <class Base>
class CheckedType : public Base {
 public:
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length >= 2) {
      const int id = (payload->data[0] << 8) | payload->data[1];
      std::lock_guard<std::mutex> lock(g_record.mutex);
      g_record.encapsulations[this->getName()].insert(id);
    }
    return Base::deserialize(payload, data);
  }
};

const char* reliability(fdds::ReliabilityQosPolicyKind k) {
  return k == fdds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort";
}
const char* durability(fdds::DurabilityQosPolicyKind k) {
  switch (k) {
    case fdds::VOLATILE_DURABILITY_QOS:
      return "volatile";
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      return "transient_local";
    default:
      return "other";
  }
}

/// Discovery of the other participants and their endpoints (as rmw_fastrtps learns the graph);
/// this participant's own endpoints are left out.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  rtps::GuidPrefix_t self;

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(g_record.mutex);
    const std::string guid = guid_hex(info.info.m_guid);
    const auto& ud = info.info.m_userData;
    json& p = g_record.participants[guid];
    p["user_data"] = std::string(ud.begin(), ud.end());
    p["status"] = info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
                          info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT
                      ? "alive"
                      : "gone";
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) return;
    if (info.info.guid().guidPrefix == self) return;
    const auto& q = info.info.m_qos;
    note(info.info.guid(), "reader", info.info.topicName().to_string(),
         info.info.typeName().to_string(), q.m_reliability.kind, q.m_durability.kind,
         std::string(q.m_userData.begin(), q.m_userData.end()), q.representation.m_value);
  }
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) return;
    if (info.info.guid().guidPrefix == self) return;
    const auto& q = info.info.m_qos;
    note(info.info.guid(), "writer", info.info.topicName().to_string(),
         info.info.typeName().to_string(), q.m_reliability.kind, q.m_durability.kind,
         std::string(q.m_userData.begin(), q.m_userData.end()), q.representation.m_value);
  }

 private:
  void note(const rtps::GUID_t& guid, const char* kind, const std::string& topic,
            const std::string& type, fdds::ReliabilityQosPolicyKind rel,
            fdds::DurabilityQosPolicyKind dur, const std::string& user_data,
            const std::vector<fdds::DataRepresentationId_t>& representation) {
    std::lock_guard<std::mutex> lock(g_record.mutex);
    json reps = json::array();
    for (auto r : representation) reps.push_back(static_cast<int>(r));
    g_record.endpoints[guid_hex(guid)] = {
        {"kind", kind},
        {"participant", hex(guid.guidPrefix.value, 12) + "000001c1"},
        {"topic", topic},
        {"type", type},
        {"reliability", reliability(rel)},
        {"durability", durability(dur)},
        {"user_data", user_data},
        {"representation", reps}};
  }
};

/// Takes every sample as it arrives and hands it to `on_sample` (on Fast DDS's thread). The
/// participant's listener has no data callbacks (mask none), so these are the ones called.
template <class T>
class TakeListener : public fdds::DataReaderListener {
 public:
  explicit TakeListener(std::function<void(const T&)> on_sample)
      : on_sample_(std::move(on_sample)) {}
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample);
    }
  }

 private:
  std::function<void(const T&)> on_sample_;
};

class Peer {
 public:
  Peer(int domain, const std::string& profile_file) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(profile_file) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load the Fast DDS profile " + profile_file);
    }
    participant_ = factory->create_participant_with_profile(domain, "dtmpc_test_participant",
                                                            &discovery_, fdds::StatusMask::none());
    if (participant_ == nullptr) throw std::runtime_error("cannot create the Fast DDS participant");
    discovery_.self = participant_->guid().guidPrefix;
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  }
  ~Peer() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport type(new CheckedType<PubSubType>());
    type.register_type(participant_);
    fdds::Topic* t =
        participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("cannot create topic " + name);
    topics_[name] = t;
    return t;
  }

  /// A reader with rclcpp's default QoS (reliable, volatile, keep last; a deeper history than 10
  /// so that no sample is replaced before this program takes it) or rmw's ros_discovery_info QoS.
  template <class PubSubType, class T>
  fdds::DataReader* reader(const std::string& name, std::function<void(const T&)> on_sample,
                           bool latched = false) {
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind =
        latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = latched ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 200;
    auto listener = std::make_unique<TakeListener<T>>(std::move(on_sample));
    fdds::DataReader* r =
        subscriber_->create_datareader(topic<PubSubType>(name), q, listener.get());
    if (r == nullptr) throw std::runtime_error("cannot create a reader of " + name);
    listeners_.push_back(std::move(listener));
    return r;
  }

  /// A writer like rclcpp's: default QoS (reliable) or SensorDataQoS (best-effort); volatile,
  /// keep last.
  template <class PubSubType>
  fdds::DataWriter* writer(const std::string& name, bool best_effort) {
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind =
        best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = best_effort ? 5 : 10;
    fdds::DataWriter* w = publisher_->create_datawriter(topic<PubSubType>(name), q);
    if (w == nullptr) throw std::runtime_error("cannot create a writer of " + name);
    return w;
  }

 private:
  DiscoveryListener discovery_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
};

int matched(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count;
}
int matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}

/// The node's outputs, recorded into g_record; also kept for the publish steps.
struct Outputs {
  std::vector<fdds::DataReader*> node_writers;  // readers matched by the node's writers
  std::mutex mutex;
  std::vector<dtmpc_msgs::msg::dds_::Plan_> plans;
  std::vector<diagnostic_msgs::msg::dds_::DiagnosticArray_> diagnostics;
};

void subscribe(Peer& peer, Outputs& out) {
  out.node_writers.push_back(peer.reader<dtmpc_msgs::msg::dds_::Plan_PubSubType>(
      "rt/dtmpc/plan", std::function<void(const dtmpc_msgs::msg::dds_::Plan_&)>(
                           [&out](const dtmpc_msgs::msg::dds_::Plan_& p) {
                             json r = plan_record(p);
                             {
                               std::lock_guard<std::mutex> lock(g_record.mutex);
                               g_record.plans.push_back(std::move(r));
                             }
                             std::lock_guard<std::mutex> lock(out.mutex);
                             out.plans.push_back(p);
                           })));
  for (const std::string name : {"rt/dtmpc/paths/z_plan", "rt/dtmpc/paths/branch_0",
                                 "rt/dtmpc/paths/branch_1", "rt/dtmpc/paths/branch_2"}) {
    auto* r = peer.reader<nav_msgs::msg::dds_::Path_PubSubType>(
        name, std::function<void(const nav_msgs::msg::dds_::Path_&)>(
                  [name](const nav_msgs::msg::dds_::Path_& p) {
                    json r = path_record(p);
                    std::lock_guard<std::mutex> lock(g_record.mutex);
                    g_record.paths[name].push_back(std::move(r));
                  }));
    if (name == "rt/dtmpc/paths/z_plan") out.node_writers.push_back(r);
  }
  out.node_writers.push_back(peer.reader<visualization_msgs::msg::dds_::MarkerArray_PubSubType>(
      "rt/dtmpc/markers", std::function<void(const visualization_msgs::msg::dds_::MarkerArray_&)>(
                              [](const visualization_msgs::msg::dds_::MarkerArray_& a) {
                                json r = markers_record(a);
                                std::lock_guard<std::mutex> lock(g_record.mutex);
                                g_record.markers.push_back(std::move(r));
                              })));
  out.node_writers.push_back(peer.reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(
      "rt/diagnostics", std::function<void(const diagnostic_msgs::msg::dds_::DiagnosticArray_&)>(
                            [&out](const diagnostic_msgs::msg::dds_::DiagnosticArray_& d) {
                              json r = diagnostics_record(d);
                              {
                                std::lock_guard<std::mutex> lock(g_record.mutex);
                                g_record.diagnostics.push_back(std::move(r));
                              }
                              std::lock_guard<std::mutex> lock(out.mutex);
                              out.diagnostics.push_back(d);
                            })));
  // rmw's graph topic: no "rt/" prefix, reliable, transient-local, keep all.
  peer.reader<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(
      "ros_discovery_info",
      std::function<void(const rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_&)>(
          [](const rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_& info) {
            json r = graph_record(info);
            std::lock_guard<std::mutex> lock(g_record.mutex);
            g_record.graph[r["gid"].get<std::string>()] = r;
          }),
      /*latched=*/true);
}

bool write_out(const std::string& file) {
  std::ofstream o(file + ".tmp");
  o << g_record.to_json().dump(1);
  o.close();
  return o.good() && std::rename((file + ".tmp").c_str(), file.c_str()) == 0;
}

/// Waits until `done` holds, polling every 20 ms; false at `deadline` or on SIGTERM.
template <class F>
bool wait_until(F done, Clock::time_point deadline) {
  while (Clock::now() < deadline && !g_stop.load()) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

int main_listen(int domain, const std::string& profile, const std::string& out_file) {
  Peer peer(domain, profile);
  Outputs out;
  subscribe(peer, out);
  const auto end = Clock::now() + std::chrono::seconds(900);
  // Ready: every writer of the node matched, and its first /diagnostics here (taken before
  // any input can have reached the node).
  const bool ready = wait_until(
      [&] {
        for (auto* r : out.node_writers) {
          if (matched(r) == 0) return false;
        }
        std::lock_guard<std::mutex> lock(out.mutex);
        return !out.diagnostics.empty();
      },
      end);
  if (ready) std::cout << "READY" << std::endl;
  while (!g_stop.load() && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!write_out(out_file)) return 3;
  return g_stop.load() && ready ? 0 : 2;
}

// ---- publish ----

struct Inputs {
  struct Ego {
    double x, y, psi, v;
  };
  Ego ego0, ego1;
  json objects0, objects1;        // arrays of objects in the run log's perception schema
  json visibility0, visibility1;  // {ego_visible_m, crossing_visible_m}
};

nav_msgs::msg::dds_::Odometry_ odometry(double t, const Inputs::Ego& e,
                                        std::optional<double> x_override = std::nullopt) {
  nav_msgs::msg::dds_::Odometry_ m;
  m.header().stamp(to_time(t));
  m.header().frame_id("map");
  m.child_frame_id("base_link");
  m.pose().pose().position().x(x_override.value_or(e.x));
  m.pose().pose().position().y(e.y);
  m.pose().pose().orientation().z(std::sin(0.5 * e.psi));
  m.pose().pose().orientation().w(std::cos(0.5 * e.psi));
  m.twist().twist().linear().x(e.v);  // REP 105: the body frame
  std::array<double, 36> cov{};
  cov[0] = cov[7] = 0.04;  // x, y [m^2]
  cov[35] = 1e-4;          // yaw [rad^2]
  m.pose().covariance(cov);
  std::array<double, 36> tcov{};
  tcov[0] = 0.01;  // v [m^2/s^2]
  m.twist().covariance(tcov);
  return m;
}

dtmpc_msgs::msg::dds_::ObjectList_ object_list(double t, const json& objects) {
  dtmpc_msgs::msg::dds_::ObjectList_ m;
  m.header().stamp(to_time(t));
  m.header().frame_id("map");
  for (const json& o : objects) {
    dtmpc_msgs::msg::dds_::Object_ ob;
    ob.id(o["id"].get<std::string>());
    ob.group(o["group"].get<std::string>());
    ob.object_class(1);  // CLASS_CAR
    ob.x_m(o["x_m"].get<double>());
    ob.y_m(o["y_m"].get<double>());
    ob.heading_rad(o["heading_rad"].get<double>());
    ob.speed_mps(o["speed_mps"].get<double>());
    const json& c = o["covariance_m2"];
    ob.covariance_m2({c[0][0].get<double>(), c[0][1].get<double>(), c[1][0].get<double>(),
                      c[1][1].get<double>()});
    ob.sigma_speed_mps(o["sigma_speed_mps"].get<double>());
    ob.existence_probability(o["existence_probability"].get<double>());
    ob.length_m(o["length_m"].get<double>());
    ob.width_m(o["width_m"].get<double>());
    dtmpc_msgs::msg::dds_::RouteHypothesis_ h;
    h.route(o["route"].get<std::string>());
    h.probability(1.0);
    h.s_on_route_m(o["s_on_route_m"].get<double>());
    ob.routes().push_back(h);
    m.objects().push_back(ob);
  }
  return m;
}

dtmpc_msgs::msg::dds_::Visibility_ visibility(double t, const json& v) {
  dtmpc_msgs::msg::dds_::Visibility_ m;
  m.header().stamp(to_time(t));
  m.header().frame_id("map");
  m.ego_visible_m(v["ego_visible_m"].get<double>());
  m.crossing_visible_m(v["crossing_visible_m"].get<std::vector<double>>());
  return m;
}

int main_publish(int domain, const std::string& profile, const std::string& inputs_file,
                 const std::string& out_file) {
  std::ifstream in(inputs_file);
  const json j = json::parse(in);
  Inputs inputs;
  const auto ego = [](const json& e) {
    return Inputs::Ego{e["x_m"].get<double>(), e["y_m"].get<double>(), e["psi_rad"].get<double>(),
                       e["v_mps"].get<double>()};
  };
  inputs.ego0 = ego(j["t0"]["ego"]);
  inputs.ego1 = ego(j["t1"]["ego"]);
  inputs.objects0 = j["t0"]["objects"];
  inputs.objects1 = j["t1"]["objects"];
  inputs.visibility0 = j["t0"];
  inputs.visibility1 = j["t1"];

  Peer peer(domain, profile);
  Outputs out;
  subscribe(peer, out);
  fdds::DataWriter* odom_reliable =
      peer.writer<nav_msgs::msg::dds_::Odometry_PubSubType>("rt/dtmpc/odom", false);
  fdds::DataWriter* odom_best_effort =
      peer.writer<nav_msgs::msg::dds_::Odometry_PubSubType>("rt/dtmpc/odom", true);
  fdds::DataWriter* objects =
      peer.writer<dtmpc_msgs::msg::dds_::ObjectList_PubSubType>("rt/dtmpc/objects", false);
  fdds::DataWriter* vis =
      peer.writer<dtmpc_msgs::msg::dds_::Visibility_PubSubType>("rt/dtmpc/visibility", false);
  const auto end = Clock::now() + std::chrono::seconds(900);
  json steps = json::object();
  const auto finish = [&](int code, const std::string& why) {
    if (!why.empty()) std::cerr << "dds_fastdds_peer: " << why << "\n";
    steps["result"] = why.empty() ? "ok" : why;
    {
      std::lock_guard<std::mutex> lock(g_record.mutex);
      g_record.steps = steps;
    }
    return write_out(out_file) ? code : 3;
  };

  // 1. Every writer matched by the node's readers, every reader by its writers (discovery on
  //    loopback takes seconds at most, even on a loaded machine).
  if (!wait_until(
          [&] {
            for (auto* r : out.node_writers) {
              if (matched(r) == 0) return false;
            }
            return matched(odom_reliable) > 0 && matched(odom_best_effort) > 0 &&
                   matched(objects) > 0 && matched(vis) > 0;
          },
          std::min(end, Clock::now() + std::chrono::seconds(120)))) {
    return finish(1, "the node's endpoints did not match");
  }
  steps["matched"] = true;

  const auto plan_for = [&](double t) -> std::optional<dtmpc_msgs::msg::dds_::Plan_> {
    std::lock_guard<std::mutex> lock(out.mutex);
    for (const auto& p : out.plans) {
      if (std::abs(p.t_s() - t) < 1e-6) return p;
    }
    return std::nullopt;
  };
  const auto publish = [&](double t, fdds::DataWriter* odom, const Inputs::Ego& e, const json& objs,
                           const json& v) {
    auto o = object_list(t, objs);
    objects->write(&o);
    auto vv = visibility(t, v);
    vis->write(&vv);
    auto m = odometry(t, e);
    odom->write(&m);
  };

  const auto accepted_for_any = [&](const std::vector<double>& stamps) {
    std::lock_guard<std::mutex> lock(out.mutex);
    for (const auto& p : out.plans) {
      for (double t : stamps) {
        if (p.accepted() && std::abs(p.t_s() - t) < 1e-6) return true;
      }
    }
    return false;
  };

  // 2. Warm-up on a time base of its own (stamps from 100 s), one odometry writer after the
  //    other: new stamps every 0.25 s until an accepted plan answers one of that writer's (the
  //    node has matched it and takes its samples; the objects and visibility came too).
  {
    double t = 100.0;
    for (fdds::DataWriter* odom : {odom_reliable, odom_best_effort}) {
      std::vector<double> sent;
      for (;;) {
        if (Clock::now() > end || g_stop.load()) {
          return finish(1, "warm-up: the node planned on no sample of an odometry writer");
        }
        if (accepted_for_any(sent)) break;
        publish(t, odom, inputs.ego0, inputs.objects0, inputs.visibility0);
        sent.push_back(t);
        t += 0.2;
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
      }
    }
    steps["warm_up"] = true;
  }

  // 3. A pause longer than the node's stale threshold, then the simulator's first perception on
  //    a time base from 0 (the node starts over: "ego stamps restarted"), through the reliable
  //    odometry writer, until the plan for t = 0 comes (repeated every 10 s: the node's odometry
  //    reader is best-effort, a repeat of a lost sample is again a restart after the pause).
  std::this_thread::sleep_for(std::chrono::seconds(3));
  {
    std::optional<dtmpc_msgs::msg::dds_::Plan_> plan;
    while (!plan) {
      if (Clock::now() > end || g_stop.load()) return finish(1, "no plan for t = 0");
      publish(0.0, odom_reliable, inputs.ego0, inputs.objects0, inputs.visibility0);
      const auto resend = Clock::now() + std::chrono::seconds(10);
      wait_until([&] { return (plan = plan_for(0.0)).has_value(); }, std::min(resend, end));
    }
    steps["t0"] = true;
  }

  // 4. The next perception through the best-effort writer, at stamps 0.2 s apart from t = 0.2,
  //    every 0.25 s, until an accepted plan answers one (one replan period after t = 0 or
  //    later; a plan for a stamp that is not accepted is a stale-input command).
  {
    std::vector<double> sent;
    double t = 0.0;
    while (!accepted_for_any(sent)) {
      if (Clock::now() > end || g_stop.load())
        return finish(1, "no plan for a best-effort odometry");
      t += 0.2;
      publish(t, odom_best_effort, inputs.ego1, inputs.objects1, inputs.visibility1);
      sent.push_back(t);
      wait_until([&] { return accepted_for_any(sent); },
                 std::min(Clock::now() + std::chrono::milliseconds(250), end));
    }
    std::lock_guard<std::mutex> lock(out.mutex);
    for (const auto& p : out.plans) {
      for (double s : sent) {
        if (p.accepted() && std::abs(p.t_s() - s) < 1e-6 && !steps.contains("best_effort_t_s")) {
          steps["best_effort_t_s"] = p.t_s();
        }
      }
    }
  }

  // 5. A NaN position: the node refuses it and says so on /diagnostics (the inputs status's
  //    last_rejection; its level is WARN, or STALE once no good ego state came for a while).
  {
    double t = 30.0;
    const auto rejected = [&] {
      std::lock_guard<std::mutex> lock(out.mutex);
      for (const auto& d : out.diagnostics) {
        for (const auto& s : d.status()) {
          for (const auto& kv : s.values()) {
            if (kv.key() == "last_rejection" &&
                kv.value().find("/dtmpc/odom") != std::string::npos &&
                kv.value().find("nan") != std::string::npos) {
              return true;
            }
          }
        }
      }
      return false;
    };
    while (!rejected()) {
      if (Clock::now() > end || g_stop.load())
        return finish(1, "the NaN odometry was not reported");
      auto m = odometry(t, inputs.ego1, std::numeric_limits<double>::quiet_NaN());
      odom_reliable->write(&m);
      t += 0.2;
      wait_until(rejected, std::min(Clock::now() + std::chrono::seconds(2), end));
    }
    steps["nan_rejected"] = true;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the diagnostics that follow
  return finish(0, "");
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "listen" && argc == 5) return main_listen(std::stoi(argv[2]), argv[3], argv[4]);
    if (mode == "publish" && argc == 6) {
      return main_publish(std::stoi(argv[2]), argv[3], argv[4], argv[5]);
    }
    std::cerr << "usage: dds_fastdds_peer listen DOMAIN PROFILE.xml OUT.json\n"
                 "       dds_fastdds_peer publish DOMAIN PROFILE.xml INPUTS.json OUT.json\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dds_fastdds_peer: " << e.what() << "\n";
    return 3;
  }
}
