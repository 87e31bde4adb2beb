// SseBroadcaster: one id sequence, history replay then live without gap or
// duplicate (also while publishing concurrently), the client cap, lagging
// clients, whole-run history eviction.

#include "dtmpc/server/sse_broadcaster.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

namespace dtmpc::server {
namespace {

using std::chrono::milliseconds;

std::vector<std::uint64_t> drain(SseClient& c, std::size_t want, milliseconds timeout) {
  std::vector<std::uint64_t> ids;
  const auto deadline = SteadyClock::now() + timeout;
  while (ids.size() < want && SteadyClock::now() < deadline) {
    for (const SseDelivery& d : c.wait(milliseconds(20))) ids.push_back(d.event->id);
  }
  return ids;
}

TEST(SseBroadcasterTest, FramesOnceWithGlobalIds) {
  SseBroadcaster b;
  EXPECT_EQ(b.publish("replan", 1, R"({"a":1})"), 1u);
  EXPECT_EQ(b.publish("run_state", 1, R"({"b":2})"), 2u);
  auto c = b.subscribe(0);
  ASSERT_TRUE(c);
  const std::vector<SseDelivery> got = c->wait(milliseconds(100));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].event->frame, "id: 1\nevent: replan\ndata: {\"a\":1}\n\n");
  EXPECT_TRUE(got[0].replay);
  b.publish("replan", 2, "{}");
  const std::vector<SseDelivery> live = c->wait(milliseconds(100));
  ASSERT_EQ(live.size(), 1u);
  EXPECT_FALSE(live[0].replay);
  EXPECT_EQ(live[0].event->id, 3u);
}

TEST(SseBroadcasterTest, ResumeWhilePublishingHasNoGapsOrDuplicates) {
  BroadcasterOptions o;
  o.client_queue_events = 4096;  // this reader may lag the whole burst: never "lagging"
  SseBroadcaster b(o);
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    for (int i = 0; i < 2000; ++i) b.publish("replan", 1, "{}");
    done = true;
  });
  // Subscribe at arbitrary moments after arbitrary ids.
  for (std::uint64_t after : {0u, 5u, 100u, 700u}) {
    while (b.last_id() < after) std::this_thread::yield();
    auto c = b.subscribe(after);
    ASSERT_TRUE(c);
    std::vector<std::uint64_t> ids;
    while (ids.empty() || ids.back() < 2000) {
      for (const SseDelivery& d : c->wait(milliseconds(50), 100000)) ids.push_back(d.event->id);
      ASSERT_FALSE(c->closed()) << c->close_reason();
    }
    ASSERT_EQ(ids.size(), 2000 - after);
    for (std::size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], after + 1 + i);
    c->close("test done");
  }
  publisher.join();
  EXPECT_TRUE(done);
  // An id from an earlier server process (beyond the last) replays everything.
  auto c = b.subscribe(1u << 30);
  EXPECT_EQ(c->first_id(), 1u);
}

TEST(SseBroadcasterTest, CapAndClose) {
  BroadcasterOptions o;
  o.max_clients = 2;
  SseBroadcaster b(o);
  auto c1 = b.subscribe(0), c2 = b.subscribe(0);
  ASSERT_TRUE(c1 && c2);
  EXPECT_FALSE(b.subscribe(0));
  EXPECT_EQ(b.stats().refused, 1u);
  c1->close("gone");
  EXPECT_TRUE(c1->closed());
  EXPECT_TRUE(c1->wait(milliseconds(1)).empty());
  auto c3 = b.subscribe(0);
  EXPECT_TRUE(c3);
  b.shutdown();
  EXPECT_TRUE(c2->closed());
  EXPECT_EQ(c2->close_reason(), "server shutting down");
  EXPECT_FALSE(b.subscribe(0));
  EXPECT_EQ(b.publish("replan", 1, "{}"), 0u);
}

TEST(SseBroadcasterTest, LaggingClientIsClosedAndResumesFromHistory) {
  BroadcasterOptions o;
  o.client_queue_events = 4;
  SseBroadcaster b(o);
  auto slow = b.subscribe(0);
  for (int i = 0; i < 10; ++i) b.publish("replan", 1, "{}");
  EXPECT_TRUE(slow->closed());
  EXPECT_EQ(slow->close_reason(), "lagging");
  EXPECT_EQ(b.stats().lagging, 1u);
  EXPECT_EQ(b.stats().clients, 0u);
  // The reconnect (Last-Event-ID 0: it had received nothing) gets all ten.
  auto again = b.subscribe(0);
  EXPECT_EQ(drain(*again, 10, milliseconds(500)).size(), 10u);
}

TEST(SseBroadcasterTest, HistoryDropsWholeFinishedRuns) {
  BroadcasterOptions o;
  o.history_bytes = 400;  // room for a few frames
  SseBroadcaster b(o);
  for (int i = 0; i < 5; ++i) b.publish("replan", 1, std::string(40, 'a'));
  for (int i = 0; i < 5; ++i) b.publish("replan", 2, std::string(40, 'b'));
  EXPECT_EQ(b.stats().history_events, 10u) << "active runs are never dropped";
  b.mark_run_finished(1);
  EXPECT_EQ(b.stats().history_events, 5u);
  auto c = b.subscribe(0);
  const std::vector<std::uint64_t> ids = drain(*c, 5, milliseconds(200));
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{6, 7, 8, 9, 10}));
}

TEST(SseBroadcasterTest, LatencyStatistics) {
  SseBroadcaster b;
  SseEvent e;
  e.made = SteadyClock::now();
  e.published = e.made + std::chrono::microseconds(10);
  for (int i = 1; i <= 100; ++i) b.note_delivery(e, e.made + std::chrono::microseconds(i));
  const BroadcasterStats s = b.stats();
  EXPECT_EQ(s.latency_samples, 100u);
  EXPECT_NEAR(s.latency_median_us, 50.5, 1.0);
  EXPECT_NEAR(s.latency_p95_us, 95.0, 1.0);
  EXPECT_FLOAT_EQ(s.latency_max_us, 100.0f);
  EXPECT_NEAR(s.queued_max_us, 90.0, 0.01);
}

}  // namespace
}  // namespace dtmpc::server
