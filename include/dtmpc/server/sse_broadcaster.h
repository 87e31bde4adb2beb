#pragma once
// The dashboard's one event stream (Server-Sent Events, docs/dashboard.md):
// every event is framed once ("id: N\nevent: TYPE\ndata: JSON\n\n") and the
// same immutable frame is shared by the history and every client.
//
// Ordering and resume: ids are one global sequence 1, 2, 3, ... in publish
// order. A client that subscribes after id L (its Last-Event-ID; 0 for a new
// page) first gets every retained event with id > L, then live events, with
// no gap and no duplicate: the history snapshot and the registration for live
// events happen under one lock. History is bounded by bytes; when it is over
// budget, the events of the oldest finished run are dropped as a whole (a
// late joiner never gets half a run).
//
// Backpressure: live events go into a bounded queue per client. A client
// whose queue overflows (it reads slower than the planner publishes) is
// closed with reason "lagging"; a browser's EventSource then reconnects with
// its Last-Event-ID and is served the missed events from the history. The
// publisher never waits for a client.
//
// Thread safety: every member function may be called from any thread.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace dtmpc::server {

using SteadyClock = std::chrono::steady_clock;

/// One framed event, shared read-only by the history and every client.
struct SseEvent {
  std::uint64_t id = 0;
  int run_id = 0;                     ///< the run it belongs to (history eviction); 0: none
  std::string frame;                  ///< the complete SSE frame, ready to write
  SteadyClock::time_point made;       ///< when its record was made (latency statistics)
  SteadyClock::time_point published;  ///< when it was framed and queued
};
using SseEventPtr = std::shared_ptr<const SseEvent>;

struct BroadcasterOptions {
  std::size_t max_clients = 16;            ///< simultaneous streams; more are refused
  std::size_t client_queue_events = 1024;  ///< live events a client may lag behind
  std::size_t history_bytes = 256u << 20;  ///< retained frames [bytes]
};

/// One delivery to a client: the event and whether it came from the history
/// replay (not counted in the latency statistics).
struct SseDelivery {
  SseEventPtr event;
  bool replay = false;
};

class SseBroadcaster;

/// One connected stream. Obtained from SseBroadcaster::subscribe(); the
/// stream's handler calls wait() in a loop and writes what it returns.
class SseClient {
 public:
  /// Up to `max_events` events (history replay first, then live), waiting at
  /// most `timeout` for the first one. Empty after a timeout (time for a
  /// heartbeat) or when the client has been closed.
  std::vector<SseDelivery> wait(std::chrono::milliseconds timeout, std::size_t max_events = 64);
  /// True once the broadcaster shut down, the queue overflowed or close() was
  /// called; wait() then returns nothing.
  bool closed() const;
  std::string close_reason() const;
  /// Ends the stream (idempotent); the broadcaster forgets the client, which
  /// frees its slot.
  void close(const std::string& reason);
  /// First event id the client will be given (the replay start).
  std::uint64_t first_id() const { return first_id_; }

 private:
  friend class SseBroadcaster;
  explicit SseClient(SseBroadcaster* owner) : owner_(owner) {}

  SseBroadcaster* owner_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<SseEventPtr> replay_;  ///< history snapshot, not bounded by the queue size
  std::deque<SseEventPtr> live_;    ///< bounded by client_queue_events
  bool closed_ = false;
  std::string close_reason_;
  std::uint64_t first_id_ = 0;
};

/// Counters of the broadcaster (GET /api/stats).
struct BroadcasterStats {
  std::size_t clients = 0;
  std::uint64_t last_id = 0;
  std::size_t history_events = 0;
  std::size_t history_bytes = 0;
  std::uint64_t refused = 0;      ///< subscriptions refused at the client cap
  std::uint64_t lagging = 0;      ///< clients closed because their queue overflowed
  std::uint64_t disconnects = 0;  ///< streams ended by the client (failed write)
  /// Record made -> frame written to the socket [us], live deliveries only,
  /// over the last kLatencySamples deliveries; and its part from publishing
  /// (framed and queued) to written, i.e. without the record's serialization.
  std::size_t latency_samples = 0;
  double latency_median_us = 0.0, latency_p95_us = 0.0, latency_max_us = 0.0;
  double queued_median_us = 0.0, queued_p95_us = 0.0, queued_max_us = 0.0;
};

class SseBroadcaster {
 public:
  static constexpr std::size_t kLatencySamples = 1 << 16;

  explicit SseBroadcaster(BroadcasterOptions options = {});
  SseBroadcaster(const SseBroadcaster&) = delete;
  SseBroadcaster& operator=(const SseBroadcaster&) = delete;

  /// Frames and publishes one event; `data` must be one line (compact JSON).
  /// Returns its id (0 after shutdown: nothing is published).
  std::uint64_t publish(std::string_view type, int run_id, std::string_view data,
                        SteadyClock::time_point made = SteadyClock::now());

  /// A new stream replaying every retained event with id > `after`; nullptr
  /// when max_clients streams are open or after shutdown. An `after` beyond
  /// the last id (ids of an earlier server process) replays everything.
  std::shared_ptr<SseClient> subscribe(std::uint64_t after);

  /// Allows the history to drop `run_id`'s events when it is over budget.
  void mark_run_finished(int run_id);

  /// Closes every stream and refuses new ones and new events.
  void shutdown();

  /// For the stream handlers: a write to the client failed, or a live frame
  /// has been written (latency statistics).
  void note_disconnect();
  void note_delivery(const SseEvent& event, SteadyClock::time_point written);

  BroadcasterStats stats() const;
  std::uint64_t last_id() const;

 private:
  friend class SseClient;
  void forget(const SseClient* client);
  void evict_locked();

  const BroadcasterOptions options_;
  mutable std::mutex mutex_;
  bool shut_down_ = false;
  std::uint64_t last_id_ = 0;
  std::deque<SseEventPtr> history_;
  std::size_t history_bytes_ = 0;
  std::vector<int> finished_runs_;  ///< eviction candidates, oldest first
  std::vector<std::shared_ptr<SseClient>> clients_;
  std::uint64_t refused_ = 0, lagging_ = 0, disconnects_ = 0;

  mutable std::mutex latency_mutex_;
  std::vector<float> latency_us_;  ///< ring of the last kLatencySamples
  std::vector<float> queued_us_;   ///< the same deliveries, from publishing
  std::size_t latency_next_ = 0;
};

}  // namespace dtmpc::server
