#pragma once
// RAII for Cyclone DDS: entities, QoS objects, owned samples of idlc types and loans, with every
// return code checked (a failure throws DdsError carrying dds_strretcode's text). Deleting an
// entity deletes its children (dds_delete), so a Participant owns everything created in it.
//
// Topic names follow ROS 2 (docs/ros2.md, "Topics and types"): the ROS topic "/dtmpc/plan" is
// the DDS topic "rt/dtmpc/plan" (ros_topic()); type names come from the idlc descriptors
// ("dtmpc_msgs::msg::dds_::Plan_"), and every endpoint carries its type's hash as rmw does.

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <dds/dds.h>

namespace dtmpc::dds {

/// A DDS call failed; code() is its return code.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// Returns rc when it is not negative; otherwise throws DdsError("<what>: <dds_strretcode(rc)>").
dds_return_t check(dds_return_t rc, const char* what);

/// The DDS topic of ROS 2 topic `ros_name` (which starts with '/'): "rt" + ros_name.
std::string ros_topic(const std::string& ros_name);

/// How many of the readers matched with `writer` requested RELIABLE.
uint32_t count_reliable_readers(dds_entity_t writer);

/// Owns one entity handle; dds_delete on destruction (children go with it). Move-only.
class Entity {
 public:
  Entity() = default;
  /// Takes ownership of a handle returned by a dds_create_* call; throws DdsError naming `what`
  /// when `handle` is an error code.
  Entity(dds_entity_t handle, const char* what);
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// A copy of `qos` with the user data ROS 2 (Iron and later) endpoints carry:
/// "typehash=RIHS01_<hex>;", the RIHS01 hash of `type` (dds/type_hash.h); `qos` unchanged (but
/// copied) for a type without a known hash. Writer and Reader apply it to every endpoint.
QosPtr with_type_hash(const dds_qos_t* qos, const dds_topic_descriptor_t* type);

/// The descriptor of an idlc type, declared once per type in dds/types.h.
template <class T>
struct TypeDescriptor;

/// A sample of an idlc type owned by C++: zero-initialised, its strings and sequences (allocated
/// with dds_alloc / dds_string_dup) freed with dds_sample_free on destruction. Move-only.
template <class T>
class OwnedSample {
 public:
  OwnedSample() { std::memset(&value_, 0, sizeof value_); }
  OwnedSample(const OwnedSample&) = delete;
  OwnedSample& operator=(const OwnedSample&) = delete;
  ~OwnedSample() { dds_sample_free(&value_, TypeDescriptor<T>::get(), DDS_FREE_CONTENTS); }
  T& operator*() { return value_; }
  const T& operator*() const { return value_; }
  T* operator->() { return &value_; }
  const T* operator->() const { return &value_; }
  T* get() { return &value_; }
  const T* get() const { return &value_; }

 private:
  T value_;
};

/// A topic with a writer of T in `participant`.
template <class T>
class Writer {
 public:
  Writer() = default;
  Writer(dds_entity_t participant, const std::string& dds_topic, const dds_qos_t* qos)
      : topic_(dds_create_topic(participant, TypeDescriptor<T>::get(), dds_topic.c_str(), nullptr,
                                nullptr),
               "dds_create_topic"),
        writer_(dds_create_writer(participant, topic_.get(),
                                  with_type_hash(qos, TypeDescriptor<T>::get()).get(), nullptr),
                "dds_create_writer") {}

  /// Publishes `sample`; with keep-last history this never waits for slow readers.
  void write(const T& sample) const { check(dds_write(writer_.get(), &sample), "dds_write"); }
  /// Number of readers currently matched.
  uint32_t matched() const {
    dds_publication_matched_status_t s{};
    check(dds_get_publication_matched_status(writer_.get(), &s),
          "dds_get_publication_matched_status");
    return s.current_count;
  }
  /// Number of readers currently matched that requested reliability (the ones this writer resends
  /// lost samples to; a best-effort reader gets each sample once at most).
  uint32_t matched_reliable() const { return count_reliable_readers(writer_.get()); }
  dds_entity_t entity() const { return writer_.get(); }

 private:
  Entity topic_;
  Entity writer_;
};

/// A topic with a reader of T in `participant`.
template <class T>
class Reader {
 public:
  Reader() = default;
  Reader(dds_entity_t participant, const std::string& dds_topic, const dds_qos_t* qos)
      : topic_(dds_create_topic(participant, TypeDescriptor<T>::get(), dds_topic.c_str(), nullptr,
                                nullptr),
               "dds_create_topic"),
        reader_(dds_create_reader(participant, topic_.get(),
                                  with_type_hash(qos, TypeDescriptor<T>::get()).get(), nullptr),
                "dds_create_reader") {}

  /// Takes every sample available now (never waits) and calls f(const T&, const
  /// dds_sample_info_t&) for each one carrying data. The samples are loaned and returned before
  /// take_all returns (also when f throws). Returns the number of data samples.
  template <class F>
  int take_all(F&& f) {
    constexpr int kBatch = 16;
    int count = 0;
    for (;;) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n =
          check(dds_take(reader_.get(), samples, infos, kBatch, kBatch), "dds_take");
      if (n == 0) return count;
      struct LoanReturn {
        dds_entity_t reader;
        void** samples;
        int n;
        ~LoanReturn() { dds_return_loan(reader, samples, n); }
      } loan{reader_.get(), samples, static_cast<int>(n)};
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        ++count;
        f(*static_cast<const T*>(samples[i]), infos[i]);
      }
      if (n < kBatch) return count;
    }
  }
  /// Number of writers currently matched.
  uint32_t matched() const {
    dds_subscription_matched_status_t s{};
    check(dds_get_subscription_matched_status(reader_.get(), &s),
          "dds_get_subscription_matched_status");
    return s.current_count;
  }
  dds_entity_t entity() const { return reader_.get(); }

 private:
  Entity topic_;
  Entity reader_;
};

/// The one-machine loopback configuration (src/dds/cyclonedds-loopback.xml, compiled in): interface
/// 127.0.0.1, no multicast, unicast discovery to the peer localhost, participant index auto up to
/// 32 (`lo` is not multicast-capable; the default index limit of 9 allows ~10 participants).
extern const char* const kLoopbackConfig;

/// Where the DDS configuration comes from (logged by the commands).
struct DdsConfigSource {
  bool from_environment = false;  ///< CYCLONEDDS_URI was set by the user
  std::string description;
};

/// Honours CYCLONEDDS_URI as a ROS 2 node does: when it is set (even to ""), Cyclone reads it
/// unchanged. When it is unset, sets it (for this process) to the one-machine loopback
/// configuration kLoopbackConfig, so node, simulator and dashboard find each other without any
/// set-up and nothing leaves the machine (docs/ros2.md). Call before the first participant.
DdsConfigSource ensure_dds_config();

/// The domain id: `requested` (--domain) if given, else ROS_DOMAIN_ID, else 0. Throws
/// std::invalid_argument naming the source when the value is not an integer in [0, 232] (DDS
/// ports 7400 + 250 d must stay below 65536).
dds_domainid_t resolve_domain(std::optional<std::string> requested);

/// A participant on `domain` with the user data ROS 2 nodes carry ("enclave=/;").
Entity make_participant(dds_domainid_t domain);

}  // namespace dtmpc::dds
