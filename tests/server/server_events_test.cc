// The SSE stream of `dtmpc serve`: replan events carry the run-log record
// (the same text as the run's log file), ids are one gapless sequence, a
// reconnect with Last-Event-ID resumes without gaps or duplicates, a late
// joiner gets the history first, the client cap answers 503 with
// Retry-After, and a client that vanishes mid-stream frees its slot.

#include <set>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

std::vector<std::uint64_t> ids_of(const std::vector<SseEvent>& events) {
  std::vector<std::uint64_t> ids;
  for (const SseEvent& e : events) {
    if (!e.id.empty()) ids.push_back(std::stoull(e.id));
  }
  return ids;
}

bool has_finished(const std::vector<SseEvent>& events, int run_id) {
  for (const SseEvent& e : events) {
    if (e.type != "run_state") continue;
    const nlohmann::json j = nlohmann::json::parse(e.data);
    if (j.at("run_id") == run_id && j.at("state") != "running" && j.at("state") != "paused") {
      return true;
    }
  }
  return false;
}

int start_run(const ServerProcess& server, double duration_s, double realtime_factor = 0.0) {
  const httplib::Result r = post_json(server, "/api/runs",
                                      {{"scenario", "phantom_cleared"},
                                       {"realtime_factor", realtime_factor},
                                       {"overrides", {{"loop.duration_s", duration_s}}}});
  if (!r || r->status != 201) throw std::runtime_error("run not started");
  return nlohmann::json::parse(r->body).at("run_id");
}

TEST(ServerEventsTest, ReplanEventsAreTheLogRecordsAndResumeWithoutDuplicates) {
  TempDir user("events");
  ServerProcess server({"--no-autostart", "--scenario-dir", user.str(), "--heartbeat-ms", "100"});
  const int id = start_run(server, 2.0);  // 5 replans: run + 5 replan + run_state events
  // A late joiner (the run may be over already) gets the whole history.
  const std::vector<SseEvent> all = read_events(
      server, [&](const auto& e) { return has_finished(e, id); }, std::chrono::seconds(120));
  ASSERT_TRUE(has_finished(all, id));
  ASSERT_EQ(all.front().type, "hello");
  const std::vector<std::uint64_t> ids = ids_of(all);
  ASSERT_GE(ids.size(), 7u);
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], i + 1) << "ids are 1, 2, 3, ...";

  // The replan events are the records of the run's log, byte for byte after
  // the two wire-only fields.
  httplib::Client c = server.client();
  const nlohmann::json log =
      nlohmann::json::parse(c.Get(("/api/runs/" + std::to_string(id) + "/log").c_str())->body);
  std::vector<nlohmann::json> records;
  for (const SseEvent& e : all) {
    if (e.type != "replan") continue;
    nlohmann::json r = nlohmann::json::parse(e.data);
    EXPECT_EQ(r.at("run_id"), id);
    EXPECT_GT(r.at("emitted_unix_ms").get<double>(), 1'600'000'000'000.0);
    // sub-millisecond resolution: "<ms>.<3 digits>" (microseconds)
    EXPECT_NE(e.data.find("\"emitted_unix_ms\":"), std::string::npos);
    const size_t at = e.data.find("\"emitted_unix_ms\":") + 18;
    const size_t end = e.data.find(',', at);
    const std::string text = e.data.substr(at, end - at);
    ASSERT_GE(text.size(), 4u) << text;
    EXPECT_EQ(text[text.size() - 4], '.') << text;
    EXPECT_LE(e.data.size(), 32u * 1024u);
    r.erase("run_id");
    r.erase("emitted_unix_ms");
    EXPECT_EQ(r.at("index"), records.size());
    records.push_back(r);
  }
  ASSERT_EQ(records.size(), log.at("steps").size());
  for (size_t i = 0; i < records.size(); ++i) EXPECT_EQ(records[i], log.at("steps")[i]) << i;
  const std::string text = c.Get(("/api/runs/" + std::to_string(id) + "/log").c_str())->body;
  for (const SseEvent& e : all) {
    if (e.type != "replan") continue;
    const std::string tail = e.data.substr(e.data.find(",\"accepted\"") + 1);
    EXPECT_NE(text.find("{" + tail), std::string::npos) << "the wire text is the file text";
  }

  // Disconnect after the 3rd event, resume with Last-Event-ID 3: the rest,
  // no duplicate, no gap.
  const std::vector<SseEvent> first = read_events(
      server, [](const auto& e) { return ids_of(e).size() >= 3; }, std::chrono::seconds(30));
  ASSERT_GE(ids_of(first).size(), 3u);
  const std::uint64_t last = ids_of(first)[2];
  const std::vector<SseEvent> rest = read_events(
      server, [&](const auto& e) { return !ids_of(e).empty() && ids_of(e).back() >= ids.back(); },
      std::chrono::seconds(30), last);
  std::vector<std::uint64_t> resumed = ids_of(rest);
  ASSERT_FALSE(resumed.empty());
  EXPECT_EQ(resumed.front(), last + 1);
  std::vector<std::uint64_t> joined(ids.begin(), ids.begin() + 3);
  joined.insert(joined.end(), resumed.begin(), resumed.end());
  EXPECT_EQ(joined, ids);

  // Live: a second run's events arrive after the history, still in sequence.
  const std::uint64_t before = ids.back();
  std::vector<SseEvent> live;
  std::thread reader([&] {
    live = read_events(
        server, [&](const auto& e) { return has_finished(e, id + 1); }, std::chrono::seconds(120),
        before);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(start_run(server, 0.8), id + 1);
  reader.join();
  const std::vector<std::uint64_t> live_ids = ids_of(live);
  ASSERT_FALSE(live_ids.empty());
  for (size_t i = 0; i < live_ids.size(); ++i) EXPECT_EQ(live_ids[i], before + 1 + i);
  // A bad Last-Event-ID is a 400, not a silent replay.
  EXPECT_EQ(c.Get("/api/events", {{"Last-Event-ID", "abc"}})->status, 400);
}

TEST(ServerEventsTest, ClientCapAndVanishingClients) {
  TempDir user("cap");
  ServerProcess server({"--no-autostart", "--scenario-dir", user.str(), "--heartbeat-ms", "100",
                        "--max-clients", "2"});
  const std::string request = "GET /api/events HTTP/1.1\r\nHost: " + server.base() +
                              "\r\nAccept: text/event-stream\r\n\r\n";
  auto clients = [&] { return get_json(server, "/api/stats").at("sse_clients").get<int>(); };
  {
    RawConnection a(server.port()), b(server.port());
    a.send(request);
    b.send(request);
    EXPECT_NE(a.read("event: hello", std::chrono::seconds(10)).find("event: hello"),
              std::string::npos);
    EXPECT_NE(b.read("event: hello", std::chrono::seconds(10)).find("event: hello"),
              std::string::npos);
    EXPECT_EQ(clients(), 2);
    // The third gets 503 with Retry-After.
    httplib::Client c = server.client();
    const httplib::Result third = c.Get("/api/events");
    ASSERT_TRUE(third);
    EXPECT_EQ(third->status, 503);
    EXPECT_FALSE(third->get_header_value("Retry-After").empty());
    EXPECT_NE(third->body.find("too many event streams"), std::string::npos);
    // Heartbeats keep flowing to the connected ones.
    EXPECT_NE(a.read(": heartbeat", std::chrono::seconds(5)).find(": heartbeat"),
              std::string::npos);
    // One vanishes mid-stream (reset, no goodbye) while a run publishes.
    const int id = start_run(server, 1.2);
    a.read("event: replan", std::chrono::seconds(60));
    a.reset();
    // Its slot is freed once a write fails (within a few heartbeats).
    EXPECT_TRUE(eventually([&] { return clients() == 1; }, std::chrono::seconds(10)))
        << "sse_clients = " << clients();
    // The other keeps receiving the run to its end.
    const std::string rest = b.read("\"state\":\"finished\"", std::chrono::seconds(120));
    EXPECT_NE(rest.find("\"state\":\"finished\""), std::string::npos);
    EXPECT_NE(rest.find("\"run_id\":" + std::to_string(id)), std::string::npos);
    // A new client fits again.
    RawConnection d(server.port());
    d.send(request);
    EXPECT_NE(d.read("event: hello", std::chrono::seconds(10)).find("HTTP/1.1 200"),
              std::string::npos);
    EXPECT_EQ(clients(), 2);
    b.close();
    d.close();
  }
  EXPECT_TRUE(eventually([&] { return clients() == 0; }, std::chrono::seconds(10)));
  const nlohmann::json stats = get_json(server, "/api/stats");
  EXPECT_GE(stats.at("disconnects").get<int>(), 3);
  EXPECT_EQ(stats.at("refused_clients"), 1);
  EXPECT_GT(stats.at("latency_us").at("samples").get<int>(), 0);
}

}  // namespace
}  // namespace dtmpc::testing
