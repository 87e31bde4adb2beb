#pragma once
// cpp-httplib's Server behind the connection gate (connection_gate.h).
//
// httplib::Server::listen_internal accepts and hands each socket to
// process_and_close_socket on its task queue; this subclass overrides that
// (virtual) step to give the socket to the gate instead, so the accepting
// thread's queue is never blocked by a client. When the gate has seen a
// complete request it calls serve() on one of its connection threads, which
// answers exactly that one request with httplib's own process_request (the
// parser, routing, pre-routing filter and handlers are httplib's) over a
// stream whose reads end at the request's deadline, and whose writes have a
// per-write timeout (a reader that stops reading is cut off, as before).

#include <chrono>
#include <memory>

#include <httplib.h>

#include "dtmpc/server/connection_gate.h"

namespace dtmpc::server::internal {

class GatedHttpServer : public httplib::Server {
 public:
  /// `threads`: connection threads (each event stream holds one for its life).
  GatedHttpServer(GateOptions gate, std::size_t threads,
                  std::chrono::milliseconds write_timeout = std::chrono::seconds(5));
  ~GatedHttpServer() override;

  /// Ends the gate (held connections closed) and waits for the connection
  /// threads; call after stop() and after the event streams were ended.
  void stop_gate();
  GateStats gate_stats() const;

 private:
  bool process_and_close_socket(socket_t sock) override;
  /// Answers one request of `r` (on a connection thread); true: keep the
  /// connection for another request.
  bool serve(const GatedRequest& r);

  std::chrono::milliseconds write_timeout_;
  std::unique_ptr<ConnectionGate> gate_;
};

}  // namespace dtmpc::server::internal
