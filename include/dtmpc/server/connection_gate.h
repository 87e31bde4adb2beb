#pragma once
// The dashboard's connection gate: what stands between accept() and the
// connection threads, so that slow or many clients cannot take the threads
// that serve everyone else (a slow-loris: connections that each trickle a
// header line every few seconds).
//
// cpp-httplib 0.11 hands every accepted socket to a pool thread at once, and
// that thread waits for the request with a timeout per read, which a trickle
// of one byte per read resets: a few dozen such connections hold every thread
// and nothing else is answered. Behind the gate, an accepted connection is
// held by one gate thread (epoll; a held connection costs a descriptor and no
// thread) until its request has arrived — the header block, and a body of up
// to peek_body_bytes, seen with MSG_PEEK and left in the socket — and only
// then is it given to a connection thread, which reads and answers it. After
// the response a keep-alive connection comes back to the gate to wait for its
// next request. So:
//   - a whole-request deadline: the request's header block (and a body the gate
//     waits for) must be complete within request_deadline of the connection's
//     acceptance, or of the first byte of a later request on a kept-alive
//     connection; a larger body is read by the connection thread against the
//     same deadline (the stream's reads end at it). However the bytes trickle,
//     the deadline does not move. An expired request gets 408 and is closed;
//     a connection that sent nothing is closed silently;
//   - a cap on open connections per client address and in total (held, being
//     served and idle alike): a connection beyond it gets 503 with
//     Retry-After and is closed at once;
//   - bounded keep-alive: an idle connection is held for keep_alive_timeout,
//     and for at most keep_alive_max_requests requests;
//   - header blocks longer than max_header_bytes get 431.
// The gate never reads a byte of a request: the connection thread parses it
// with cpp-httplib as before, so routing, the request filter
// (http_security.h) and every handler are unchanged.

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace dtmpc::server {

struct GateOptions {
  std::size_t max_connections = 256;             ///< open at once, all clients
  std::size_t max_connections_per_client = 128;  ///< open at once from one address
  std::chrono::milliseconds request_deadline{5000};
  std::chrono::milliseconds keep_alive_timeout{5000};
  int keep_alive_max_requests = 100;
  std::size_t max_header_bytes = 16384;
  /// Bodies up to this size (Content-Length) are waited for in the gate;
  /// larger ones, chunked ones and those after `Expect: 100-continue` are
  /// read by the connection thread.
  std::size_t peek_body_bytes = 16384;
};

/// What the gate knows of a request it hands over.
struct GatedRequest {
  int fd = -1;
  std::chrono::steady_clock::time_point deadline;  ///< the whole request must be read by then
  std::size_t header_bytes = 0;  ///< the header block, up to and including the blank line
  /// The body's length from Content-Length (0 without one); -1 with a
  /// Transfer-Encoding (the length is not known in advance).
  long long content_length = 0;
  bool body_present = false;  ///< the whole body is in the socket already
  int request_number = 0;     ///< 1 for the connection's first request
  bool last_request = false;  ///< keep_alive_max_requests reached: answer with Connection: close
};

/// Counters for tests and GET /api/stats.
struct GateStats {
  std::size_t open = 0;       ///< connections open now (held, being served, idle)
  std::size_t held = 0;       ///< waiting in the gate for a request
  std::size_t refused = 0;    ///< over a cap (503)
  std::size_t timed_out = 0;  ///< deadline expired (408 or silent close)
  std::size_t oversized = 0;  ///< header block too long (431)
  std::size_t served = 0;     ///< requests handed to a connection thread
};

class ConnectionGate {
 public:
  /// serve(request) runs on a connection thread for each complete request and
  /// returns whether the connection stays open for another request (it then
  /// comes back to the gate); otherwise the gate closes it. `threads` is the
  /// number of connection threads.
  using Serve = std::function<bool(const GatedRequest&)>;
  ConnectionGate(GateOptions options, std::size_t threads, Serve serve);
  ~ConnectionGate();  ///< stop()
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;

  /// Takes an accepted socket (from any thread); the gate owns it from now on.
  void admit(int fd);
  /// Closes every held connection, ends the gate thread and waits for the
  /// connection threads (their streams must end: e.g. SSE shutdown and
  /// shutdown_accepted_connections()). Idempotent.
  void stop();
  GateStats stats() const;
  const GateOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtmpc::server
