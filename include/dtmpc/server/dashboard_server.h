#pragma once
// `dtmpc serve`: the browser dashboard's HTTP server (cpp-httplib). It serves
// the built page (static_files.h), the REST API and the SSE stream
// (docs/dashboard.md), behind the request filter of http_security.h.
//
// Threads: one listening thread (run()), the connection gate's thread
// (connection_gate.h: it holds every connection until its request has
// arrived, with a whole-request deadline, per-client and total caps and
// bounded keep-alive), a fixed pool of max_sse_clients + request_threads
// connection threads that answer complete requests (an SSE stream holds one
// for its life; the cap keeps request threads free), one worker thread per
// closed-loop run (run_manager.h). Nothing plans on a connection thread, and
// no slow client holds one while it sends.
//
// Shutdown (stop(), from any thread, e.g. a signal-waiting one): every SSE
// stream is closed, the listening socket and the accepted connections are
// shut down, runs are asked to stop at their next replan boundary. run()
// returns once the connection threads have ended; runs still inside a solve
// after `shutdown_grace` are left to the process exit (see RunManager).

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dtmpc/server/connection_gate.h"
#include "dtmpc/server/run_manager.h"

namespace dtmpc::server {

struct ServerOptions {
  std::string bind_address = "127.0.0.1";
  int port = 8080;  ///< 0: an ephemeral port (see DashboardServer::port())
  /// Extra Host names accepted when bound to a non-loopback address.
  std::vector<std::string> allowed_hosts;
  std::string web_dir;               ///< built page assets (web/dist)
  std::string builtin_scenario_dir;  ///< scenarios/ (with defaults.json)
  std::string user_scenario_dir;     ///< saved scenarios
  std::string default_scenario = "phantom_cleared";
  /// Start a run of the default scenario when the server starts, so that a
  /// page opened later sees a plan at once (it replays the history).
  bool autostart = true;
  double default_realtime_factor = 1.0;  ///< of runs whose request gives none
  std::size_t max_sse_clients = 16;
  std::size_t request_threads = 8;
  std::chrono::milliseconds heartbeat{1000};      ///< SSE comment interval (disconnect detection)
  std::size_t max_body_bytes = 1u << 20;          ///< larger request bodies get 413
  std::chrono::milliseconds shutdown_grace{600};  ///< wait for runs inside a solve
  GateOptions gate;  ///< connection caps, request deadline, keep-alive (connection_gate.h)
  RunManagerOptions runs;
  BroadcasterOptions events;
};

class DashboardServer {
 public:
  /// Checks the options (scenario directory, default scenario); throws
  /// std::runtime_error naming the problem.
  explicit DashboardServer(ServerOptions options);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  /// Binds the listening socket; returns the port (the real one for port 0).
  /// Throws std::runtime_error when the address cannot be bound.
  int bind();
  /// Serves until stop(); starts the autostart run first. Returns false when
  /// listening failed.
  bool run();
  /// Thread-safe and idempotent; see the header comment.
  void stop();

  int port() const;
  const ServerOptions& options() const;
  /// Runs that were still solving after the shutdown grace (0 normally).
  int detached_runs() const;

  /// For streams published from outside the run manager (`dtmpc serve --dds`): the event stream
  /// and a run id of their own (RunManager::reserve_id).
  std::shared_ptr<SseBroadcaster> events() const;
  int reserve_run_id();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtmpc::server
