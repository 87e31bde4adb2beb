// `dtmpc serve` under slow and many clients (the connection gate,
// include/dtmpc/server/connection_gate.h): 100 connections that each trickle
// a header line (a slow-loris) do not keep GET /api/info or an existing
// client's event stream from answering; a trickled request ends at its
// deadline however often a byte arrives; connections beyond the per-client and
// total caps are refused at once; keep-alive is bounded in time and requests;
// pipelined requests are answered in order. Bounds are generous (a loaded
// machine under ctest -j2); the latencies measured are printed, not asserted.

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

/// A TCP connection to 127.0.0.1:port from the loopback address `source`
/// (127.0.0.x: a different client address on this machine).
class SourcedConnection {
 public:
  SourcedConnection(int port, const char* source) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in from{};
    from.sin_family = AF_INET;
    ::inet_pton(AF_INET, source, &from.sin_addr);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&from), sizeof from) != 0) {
      throw std::runtime_error(std::string("bind to ") + source + " failed");
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error("connect failed");
    }
  }
  ~SourcedConnection() { ::close(fd_); }
  bool send(const std::string& s) {
    return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
  }
  /// Bytes received within `timeout`, until the peer closes ("" if none).
  std::string read_all(milliseconds timeout) {
    std::string out;
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, static_cast<size_t>(n));
    }
    return out;
  }
  /// Whether the peer has closed or sent something (without waiting).
  bool touched() {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
  }
  bool closed() const { return closed_; }

 private:
  int fd_ = -1;
  bool closed_ = false;
};

std::string host_line(const ServerProcess& s) { return "Host: " + s.base() + "\r\n"; }

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

TEST(ServerSlowClients, InfoAndAnEventStreamAnswerWhile100SlowConnectionsTrickle) {
  // the deadline far beyond the test: the slow connections stay held throughout
  ServerProcess server(
      {"--no-autostart", "--heartbeat-ms", "200", "--request-deadline-ms", "120000"});
  // an existing client's event stream, connected before the slow clients
  RawConnection sse(server.port());
  sse.send("GET /api/events HTTP/1.1\r\n" + host_line(server) + "\r\n");
  ASSERT_NE(sse.read("event: hello", seconds(20)).find("event: hello"), std::string::npos);

  std::vector<std::unique_ptr<SourcedConnection>> slow;
  for (int i = 0; i < 100; ++i) {
    slow.push_back(std::make_unique<SourcedConnection>(server.port(), "127.0.0.1"));
    ASSERT_TRUE(slow.back()->send("GET /api/info HTTP/1.1\r\n"));
  }
  // each trickles one header line every 500 ms (a read timeout would restart at every line);
  // the thread ends with this scope, also when an assertion returns early
  struct Trickle {
    std::atomic<bool> on{true};
    std::thread thread;
    ~Trickle() {
      on = false;
      if (thread.joinable()) thread.join();
    }
  } trickle;
  trickle.thread = std::thread([&] {
    for (int round = 0; trickle.on; ++round) {
      for (size_t i = 0; i < slow.size(); ++i) {
        slow[i]->send("X-Slow-" + std::to_string(round) + ": " + std::to_string(i) + "\r\n");
      }
      for (int t = 0; t < 25 && trickle.on; ++t) std::this_thread::sleep_for(milliseconds(20));
    }
  });
  // all 100 are held by the server (waiting for the rest of their requests)
  nlohmann::json stats;
  const bool held = eventually(
      [&] {
        stats = get_json(server, "/api/stats");
        return stats.at("connections").at("held").get<int>() >= 100;
      },
      seconds(60));
  ASSERT_TRUE(held) << stats.dump();

  // GET /api/info answers, on a fresh connection, while they trickle
  httplib::Client c("127.0.0.1", server.port());
  c.set_connection_timeout(seconds(5));
  c.set_read_timeout(seconds(5));
  const auto t0 = Clock::now();
  const httplib::Result info = c.Get("/api/info");
  const double info_ms = ms_since(t0);
  ASSERT_TRUE(info) << "GET /api/info: " << httplib::to_string(info.error()) << " after " << info_ms
                    << " ms with 100 slow connections";
  EXPECT_EQ(info->status, 200);
  // the event stream still delivers: after what it has sent so far, a new heartbeat arrives
  const std::string before = sse.read("\x01never", milliseconds(300));
  const auto t1 = Clock::now();
  std::string after = before;
  while (ms_since(t1) < 5000 && after.find(": heartbeat", before.size()) == std::string::npos) {
    after = sse.read("\x01never", milliseconds(20));
  }
  const double sse_ms = ms_since(t1);
  EXPECT_NE(after.find(": heartbeat", before.size()), std::string::npos)
      << "no event on the existing stream within 5 s";

  // ... and the slow connections were still open and unanswered all along
  int untouched = 0;
  for (auto& s : slow) untouched += s->touched() ? 0 : 1;
  EXPECT_EQ(untouched, 100);
  std::printf("with 100 slow connections held: GET /api/info %.1f ms, next SSE heartbeat %.1f ms\n",
              info_ms, sse_ms);
}

TEST(ServerSlowClients, ATrickledRequestEndsAtItsDeadline) {
  ServerProcess server({"--no-autostart", "--request-deadline-ms", "1000"});
  SourcedConnection c(server.port(), "127.0.0.1");
  ASSERT_TRUE(c.send("GET /api/info HTTP/1.1\r\n"));
  // one header byte every 100 ms, for up to 30 s: the deadline must not move
  const auto t0 = Clock::now();
  std::string got;
  for (int i = 0; i < 300 && got.empty() && !c.closed(); ++i) {
    c.send("X");
    got = c.read_all(milliseconds(100));
  }
  got += c.read_all(milliseconds(500));
  const double ms = ms_since(t0);
  EXPECT_EQ(status_of(got), 408) << got;
  EXPECT_LT(ms, 30000.0) << "the trickle was never cut off";
  std::printf(
      "a request trickled at 10 bytes/s was answered 408 after %.0f ms (deadline 1000 ms)\n", ms);
  // a connection that sends nothing is closed silently at the deadline
  SourcedConnection idle(server.port(), "127.0.0.1");
  EXPECT_EQ(idle.read_all(seconds(30)), "");
  EXPECT_TRUE(idle.closed());
}

TEST(ServerSlowClients, ConnectionsBeyondTheCapsAreRefusedAtOnce) {
  ServerProcess server(
      {"--no-autostart", "--max-connections", "6", "--max-connections-per-client", "4"});
  std::vector<std::unique_ptr<SourcedConnection>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<SourcedConnection>(server.port(), "127.0.0.1"));
  }
  // the fifth from the same address: 503 with Retry-After, closed
  SourcedConnection fifth(server.port(), "127.0.0.1");
  const std::string refused = fifth.read_all(seconds(20));
  EXPECT_EQ(status_of(refused), 503) << refused;
  EXPECT_NE(refused.find("Retry-After: 2"), std::string::npos);
  EXPECT_NE(refused.find("at most 4"), std::string::npos) << refused;
  // other addresses fill the total of 6; the seventh is refused
  for (int i = 0; i < 2; ++i) {
    held.push_back(std::make_unique<SourcedConnection>(server.port(), "127.0.0.2"));
  }
  const bool six = eventually(
      [&] {
        SourcedConnection probe(server.port(), "127.0.0.3");
        const std::string r = probe.read_all(seconds(2));
        return status_of(r) == 503 && r.find("at most 6") != std::string::npos;
      },
      seconds(20));
  EXPECT_TRUE(six);
  // a held connection may still send its request and be answered
  ASSERT_TRUE(held[0]->send("GET /api/info HTTP/1.1\r\n" + host_line(server) +
                            "Connection: close\r\n\r\n"));
  EXPECT_EQ(status_of(held[0]->read_all(seconds(20))), 200);
  // once one is closed, a new client gets in
  held.clear();
  const bool in = eventually(
      [&] {
        SourcedConnection probe(server.port(), "127.0.0.3");
        probe.send("GET /api/info HTTP/1.1\r\n" + host_line(server) + "Connection: close\r\n\r\n");
        return status_of(probe.read_all(seconds(5))) == 200;
      },
      seconds(20));
  EXPECT_TRUE(in);
}

TEST(ServerSlowClients, KeepAliveIsBoundedAndPipelinedRequestsAreAnsweredInOrder) {
  ServerProcess server({"--no-autostart", "--keep-alive-ms", "500", "--keep-alive-requests", "3"});
  SourcedConnection c(server.port(), "127.0.0.1");
  const std::string get = "GET /api/info HTTP/1.1\r\n" + host_line(server) + "\r\n";
  const std::string missing = "GET /no-such-file HTTP/1.1\r\n" + host_line(server) + "\r\n";
  // three pipelined requests in one write: 200, 404, 200; the third (the last
  // this connection may carry) says Connection: close and the server closes
  ASSERT_TRUE(c.send(get + missing + get));
  std::string all;
  for (int i = 0; i < 200 && !c.closed(); ++i) all += c.read_all(milliseconds(100));
  EXPECT_TRUE(c.closed());
  std::vector<int> statuses;
  for (size_t at = all.find("HTTP/1.1 "); at != std::string::npos;
       at = all.find("HTTP/1.1 ", at + 1)) {
    statuses.push_back(std::stoi(all.substr(at + 9, 3)));
  }
  EXPECT_EQ(statuses, (std::vector<int>{200, 404, 200})) << all;
  EXPECT_NE(all.rfind("Connection: close"), std::string::npos);
  // an idle kept-alive connection is closed after the keep-alive time
  SourcedConnection idle(server.port(), "127.0.0.1");
  ASSERT_TRUE(idle.send(get));
  const auto t0 = Clock::now();
  const std::string first = idle.read_all(seconds(30));
  EXPECT_EQ(status_of(first), 200);
  EXPECT_TRUE(idle.closed()) << "kept open for " << ms_since(t0) << " ms";
}

}  // namespace
}  // namespace dtmpc::testing
