#include "dtmpc/dds/entities.h"

#include <cerrno>
#include <cstdlib>
#include <vector>

#include "dtmpc/dds/type_hash.h"

namespace dtmpc::dds {

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

std::string ros_topic(const std::string& ros_name) {
  if (ros_name.empty() || ros_name[0] != '/') {
    throw std::invalid_argument("ROS topic names start with '/', got '" + ros_name + "'");
  }
  return "rt" + ros_name;
}

uint32_t count_reliable_readers(dds_entity_t writer) {
  std::vector<dds_instance_handle_t> handles(8);
  for (;;) {
    const dds_return_t n =
        check(dds_get_matched_subscriptions(writer, handles.data(), handles.size()),
              "dds_get_matched_subscriptions");
    if (static_cast<size_t>(n) <= handles.size()) {
      handles.resize(static_cast<size_t>(n));
      break;
    }
    handles.resize(static_cast<size_t>(n));  // more matched than room: ask again
  }
  uint32_t reliable = 0;
  for (const dds_instance_handle_t h : handles) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, h);
    if (ep == nullptr) continue;  // unmatched in between
    dds_reliability_kind_t kind = DDS_RELIABILITY_BEST_EFFORT;
    dds_duration_t blocking = 0;
    // A reader's QoS without the policy has the default of readers: best-effort.
    if (dds_qget_reliability(ep->qos, &kind, &blocking) && kind == DDS_RELIABILITY_RELIABLE) {
      ++reliable;
    }
    dds_builtintopic_free_endpoint(ep);
  }
  return reliable;
}

QosPtr with_type_hash(const dds_qos_t* qos, const dds_topic_descriptor_t* type) {
  QosPtr copy(dds_create_qos());
  if (qos != nullptr) check(dds_copy_qos(copy.get(), qos), "dds_copy_qos");
  if (const char* hash = known_type_hash(type->m_typename)) {
    const std::string user_data = std::string("typehash=") + hash + ";";
    dds_qset_userdata(copy.get(), user_data.data(), user_data.size());
  }
  return copy;
}

Entity::Entity(dds_entity_t handle, const char* what) : handle_(check(handle, what)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::reset() {
  // A failure here (the entity is gone already, e.g. with its parent) leaves nothing to free.
  if (handle_ > 0) (void)dds_delete(handle_);
  handle_ = 0;
}

DdsConfigSource ensure_dds_config() {
  if (const char* uri = std::getenv("CYCLONEDDS_URI")) {
    return {true, std::string("CYCLONEDDS_URI from the environment (") +
                      (uri[0] == '\0' ? "empty: Cyclone DDS defaults" : "as given") + ")"};
  }
  if (setenv("CYCLONEDDS_URI", kLoopbackConfig, /*overwrite=*/0) != 0) {
    throw std::runtime_error("cannot set CYCLONEDDS_URI for the loopback configuration");
  }
  return {false,
          "CYCLONEDDS_URI unset: the one-machine loopback configuration "
          "(src/dds/cyclonedds-loopback.xml; docs/ros2.md)"};
}

dds_domainid_t resolve_domain(std::optional<std::string> requested) {
  std::string source = "--domain";
  if (!requested) {
    const char* env = std::getenv("ROS_DOMAIN_ID");
    if (env == nullptr || env[0] == '\0') return 0;
    requested = env;
    source = "ROS_DOMAIN_ID";
  }
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(requested->c_str(), &end, 10);
  if (errno != 0 || end == requested->c_str() || *end != '\0' || v < 0 || v > 232) {
    throw std::invalid_argument(source +
                                " must be an integer in [0, 232] (DDS ports 7400 + 250 "
                                "x domain), got '" +
                                *requested + "'");
  }
  return static_cast<dds_domainid_t>(v);
}

Entity make_participant(dds_domainid_t domain) {
  QosPtr qos(dds_create_qos());
  static constexpr char kUserData[] = "enclave=/;";
  dds_qset_userdata(qos.get(), kUserData, sizeof kUserData - 1);
  return Entity(dds_create_participant(domain, qos.get(), nullptr), "dds_create_participant");
}

}  // namespace dtmpc::dds
