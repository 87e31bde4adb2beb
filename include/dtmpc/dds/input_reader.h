#pragma once
// A measurement input topic (ego state, objects, visibility) read from best-effort and reliable
// publishers alike, keeping the resends a reliable publisher offers (docs/ros2.md, QoS).
//
// DDS matches a reader with a writer when the writer offers at least the reliability (and the
// durability) the reader requests. A best-effort reader (sensor_qos()) therefore matches every
// publisher — rclcpp's SensorDataQoS and its default alike — but receives even a reliable
// publisher's samples best-effort: one that is lost, or sent before the reader knew the writer,
// never comes. The simulator's lockstep (dds/dds_sim.h) waits for the plan answering each ego
// state it publishes and must not lose one, so an InputReader holds two readers of the topic in
// one participant:
//   - a reliable one (ros_qos(durability)), matched by the reliable writers (of at least that
//     durability), which get their resends;
//   - a best-effort one (sensor_qos()), matched by every writer, of whose samples take_all hands
//     on only those of writers the reliable reader does not match (decided from the writer's
//     offered QoS, so no sample is seen twice).
// A ROS 2 tool lists both subscriptions (`ros2 topic info -v`), and a best-effort publisher's
// rclcpp reports the reliable one once as requesting an incompatible QoS (RELIABILITY), while its
// samples reach the best-effort one.

#include <cstdint>
#include <map>
#include <string>

#include "dtmpc/dds/entities.h"
#include "dtmpc/dds/qos.h"

namespace dtmpc::dds {

template <class T>
class InputReader {
 public:
  InputReader() = default;
  /// Both readers of `dds_topic` in `participant`, the reliable one of `durability` (a
  /// transient-local one also receives a transient-local writer's last sample on joining);
  /// throws DdsError.
  InputReader(dds_entity_t participant, const std::string& dds_topic,
              Durability durability = Durability::kVolatile)
      : reliable_(participant, dds_topic, ros_qos(durability, kDepth).get()),
        best_effort_(participant, dds_topic, sensor_qos().get()),
        reliable_needs_transient_local_(durability == Durability::kTransientLocal) {}

  /// Takes every sample available now from both readers (never waits) and calls
  /// f(const T&, const dds_sample_info_t&) once per published sample: the reliable reader's, then
  /// the best-effort reader's of the writers the reliable one does not match. Returns the number
  /// handed to f. Samples of one writer keep their order; samples of different writers never had
  /// one.
  template <class F>
  int take_all(F&& f) {
    int count = reliable_.take_all(f);
    best_effort_.take_all([&](const T& sample, const dds_sample_info_t& info) {
      if (reaches_reliable_reader(info.publication_handle)) return;
      ++count;
      f(sample, info);
    });
    return count;
  }

  /// Writers currently matched (the best-effort reader matches every one).
  uint32_t matched() const { return best_effort_.matched(); }
  dds_entity_t reliable_entity() const { return reliable_.entity(); }
  dds_entity_t best_effort_entity() const { return best_effort_.entity(); }

 private:
  /// The reliable reader's history: samples kept per topic until taken (as many as the
  /// best-effort reader's).
  static constexpr int32_t kDepth = 10;

  /// Whether the writer `publication` matches the reliable reader too: it offers reliability and
  /// (for a transient-local reliable reader) transient-local durability. A writer no longer
  /// matched and not seen before is taken as one that does: its sample is dropped rather than
  /// possibly taken twice.
  bool reaches_reliable_reader(dds_instance_handle_t publication) {
    if (const auto it = reaches_reliable_.find(publication); it != reaches_reliable_.end()) {
      return it->second;
    }
    dds_builtintopic_endpoint_t* ep =
        dds_get_matched_publication_data(best_effort_.entity(), publication);
    if (ep == nullptr) return true;
    // A writer's QoS without a policy has the writers' default: reliable, volatile.
    dds_reliability_kind_t reliability = DDS_RELIABILITY_RELIABLE;
    dds_duration_t blocking = 0;
    (void)dds_qget_reliability(ep->qos, &reliability, &blocking);
    dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
    (void)dds_qget_durability(ep->qos, &durability);
    dds_builtintopic_free_endpoint(ep);
    const bool reaches =
        reliability == DDS_RELIABILITY_RELIABLE &&
        (!reliable_needs_transient_local_ || durability != DDS_DURABILITY_VOLATILE);
    reaches_reliable_[publication] = reaches;
    return reaches;
  }

  Reader<T> reliable_;
  Reader<T> best_effort_;
  bool reliable_needs_transient_local_ = false;
  std::map<dds_instance_handle_t, bool> reaches_reliable_;
};

}  // namespace dtmpc::dds
