#pragma once
// Ending the accepted connections of a stopped cpp-httplib server.
//
// cpp-httplib 0.11's Server::stop() closes only the listening socket; a
// worker thread waiting for the next request of an idle keep-alive
// connection only notices after the keep-alive timeout (seconds), and the
// thread pool's shutdown waits for it. Shutting those sockets down (not
// closing them: the worker that owns each fd still closes it) wakes every
// such wait at once, so the server stops within milliseconds.

namespace dtmpc::server {

/// Shuts down (SHUT_RDWR) every connected TCP socket of this process whose
/// local port is `port`, found through /proc/self/fd. Call after
/// Server::stop(), when no connection can be accepted any more. Returns the
/// number of sockets shut down.
int shutdown_accepted_connections(int port);

}  // namespace dtmpc::server
