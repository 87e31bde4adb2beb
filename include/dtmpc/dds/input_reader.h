#pragma once
// A measurement input topic (ego state, objects, visibility) read from best-effort and reliable
// publishers alike, keeping the resends a reliable publisher offers (docs/ros2.md, QoS).
//
// DDS matches a reader with a writer when the writer offers at least the reliability the reader
// requests. A best-effort reader (sensor_qos()) therefore matches every publisher — rclcpp's
// SensorDataQoS and its default alike — but receives even a reliable publisher's samples
// best-effort: one that is lost, or sent before the reader knew the writer, never comes. The
// simulator's lockstep (dds/dds_sim.h) waits for the plan answering each ego state it publishes
// and must not lose one, so an InputReader holds two readers of the topic in one participant:
//   - a reliable one (ros_qos()), matched by the reliable writers, which get their resends;
//   - a best-effort one (sensor_qos()), matched by every writer, of whose samples take_all hands
//     on only those of writers that offer best-effort, so no sample is seen twice.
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
  /// Both readers of `dds_topic` in `participant`; throws DdsError.
  InputReader(dds_entity_t participant, const std::string& dds_topic)
      : reliable_(participant, dds_topic, ros_qos().get()),
        best_effort_(participant, dds_topic, sensor_qos().get()) {}

  /// Takes every sample available now from both readers (never waits) and calls
  /// f(const T&, const dds_sample_info_t&) once per published sample: the reliable reader's, then
  /// the best-effort reader's of best-effort writers. Returns the number handed to f. Samples of
  /// one writer keep their order; samples of different writers never had one.
  template <class F>
  int take_all(F&& f) {
    int count = reliable_.take_all(f);
    best_effort_.take_all([&](const T& sample, const dds_sample_info_t& info) {
      if (!offers_best_effort_only(info.publication_handle)) return;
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
  /// Whether the writer `publication` offers best-effort (its samples reach only the best-effort
  /// reader). A writer no longer matched and not seen before is taken as not: its samples are
  /// dropped rather than possibly taken twice.
  bool offers_best_effort_only(dds_instance_handle_t publication) {
    if (const auto it = best_effort_writers_.find(publication); it != best_effort_writers_.end()) {
      return it->second;
    }
    dds_builtintopic_endpoint_t* ep =
        dds_get_matched_publication_data(best_effort_.entity(), publication);
    if (ep == nullptr) return false;
    dds_reliability_kind_t kind = DDS_RELIABILITY_BEST_EFFORT;
    dds_duration_t blocking = 0;
    // A writer's QoS without the policy has the default of writers: reliable.
    const bool best_effort = dds_qget_reliability(ep->qos, &kind, &blocking)
                                 ? kind == DDS_RELIABILITY_BEST_EFFORT
                                 : false;
    dds_builtintopic_free_endpoint(ep);
    best_effort_writers_[publication] = best_effort;
    return best_effort;
  }

  Reader<T> reliable_;
  Reader<T> best_effort_;
  std::map<dds_instance_handle_t, bool> best_effort_writers_;
};

}  // namespace dtmpc::dds
