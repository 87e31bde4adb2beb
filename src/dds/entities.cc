#include "dtmpc/dds/entities.h"

#include <cerrno>
#include <cstdlib>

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
