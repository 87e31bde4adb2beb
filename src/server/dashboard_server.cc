#include "dtmpc/server/dashboard_server.h"

#include <atomic>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "dtmpc/server/connections.h"
#include "dtmpc/server/http_security.h"
#include "dtmpc/solvers/backend_registry.h"

#include "api.h"
#include "gated_http_server.h"
#include <sys/socket.h>

namespace dtmpc::server {

namespace {

/// The backends the API offers: the solver registry's entries (the same list
/// as loop.solver and `dtmpc compare`), with the page's field names; an
/// unavailable one carries the registry's reason.
nlohmann::json api_backends() {
  nlohmann::json out = nlohmann::json::array();
  for (const BackendInfo& b : solver_backends()) {
    out.push_back({{"name", b.name},
                   {"available", b.available},
                   {"reason", b.unavailable_reason},
                   {"description", b.description}});
  }
  return out;
}

std::string status_text(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 403:
      return "forbidden";
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 413:
      return "request body too large";
    case 414:
      return "request URI too long";
    case 415:
      return "unsupported media type";
    case 416:
      return "range not satisfiable";
    case 500:
      return "internal server error";
    case 503:
      return "service unavailable";
    default:
      return "HTTP status " + std::to_string(status);
  }
}

std::int64_t unix_ms_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct DashboardServer::Impl {
  explicit Impl(ServerOptions o)
      : options(std::move(o)),
        store(options.builtin_scenario_dir, options.user_scenario_dir),
        events(std::make_shared<SseBroadcaster>([&] {
          BroadcasterOptions b = options.events;
          b.max_clients = options.max_sse_clients;
          return b;
        }())),
        runs(events, options.runs),
        files(options.web_dir),
        http(options.gate, options.max_sse_clients + options.request_threads) {}

  ServerOptions options;
  ScenarioStore store;
  std::shared_ptr<SseBroadcaster> events;
  RunManager runs;
  StaticFiles files;
  internal::ApiContext ctx;
  SecurityPolicy policy;
  internal::GatedHttpServer http;
  int port = -1;
  std::once_flag stopped;
  std::atomic<bool> stop_requested{false};
  std::atomic<int> detached{0};
};

DashboardServer::DashboardServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& m = *impl_;
  const ServerOptions& o = m.options;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(
          std::filesystem::path(o.builtin_scenario_dir) / "defaults.json", ec)) {
    throw std::runtime_error("no defaults.json in the scenario directory '" +
                             o.builtin_scenario_dir + "'");
  }
  if (!m.store.find(o.default_scenario)) {
    throw std::runtime_error("no scenario named '" + o.default_scenario + "' in " +
                             o.builtin_scenario_dir + " or " + o.user_scenario_dir);
  }
  m.ctx.options = &m.options;
  m.ctx.store = &m.store;
  m.ctx.runs = &m.runs;
  m.ctx.events = m.events;
  m.ctx.files = &m.files;
  m.ctx.backends = api_backends();
  m.ctx.started_unix_ms = unix_ms_now();
  m.ctx.gate_stats = [&m] { return m.http.gate_stats(); };
  m.policy.widened = !is_loopback_address(o.bind_address);
  m.policy.allowed_hosts = o.allowed_hosts;

  httplib::Server& http = m.http;  // its connection threads are the gate's (gated_http_server.h)
  http.set_payload_max_length(o.max_body_bytes);
  http.set_tcp_nodelay(true);
  // cpp-httplib's default also sets SO_REUSEPORT, which lets a second
  // `dtmpc serve` bind the same port and silently take half the
  // connections; SO_REUSEADDR alone only allows a quick restart.
  http.set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Reads end at the gate's request deadline and keep-alive is the gate's; the
  // write timeout of the gated stream is 5 s per write.
  http.set_read_timeout(5);
  http.set_write_timeout(5);
  http.set_pre_routing_handler([&m](const httplib::Request& req, httplib::Response& res) {
    RequestFacts facts;
    facts.method = req.method;
    facts.path = req.path;
    facts.host = req.get_header_value("Host");
    facts.has_origin = req.has_header("Origin");
    facts.origin = req.get_header_value("Origin");
    facts.sec_fetch_site = req.get_header_value("Sec-Fetch-Site");
    facts.content_type = req.get_header_value("Content-Type");
    if (const std::optional<Refusal> r = check_request(facts, m.policy)) {
      internal::send_error(res, {r->status, r->reason});
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_error_handler([&m](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = status_text(res.status);
    if (res.status == 413) {
      message = "request body larger than " + std::to_string(m.options.max_body_bytes) + " bytes";
    }
    internal::send_error(res, {res.status, message});
  });
  internal::register_scenario_routes(http, m.ctx);
  internal::register_run_routes(http, m.ctx);
  internal::register_event_stream(http, m.ctx);
  internal::register_static_routes(http, m.ctx);
}

DashboardServer::~DashboardServer() { stop(); }

int DashboardServer::bind() {
  Impl& m = *impl_;
  const int port = m.options.port;
  if (port == 0) {
    m.port = m.http.bind_to_any_port(m.options.bind_address);
  } else {
    m.port = m.http.bind_to_port(m.options.bind_address, port) ? port : -1;
  }
  if (m.port <= 0) {
    throw std::runtime_error("cannot listen on " + m.options.bind_address + ":" +
                             std::to_string(port) +
                             " (address in use? another dtmpc serve? try --port 0)");
  }
  m.policy.port = m.port;
  return m.port;
}

bool DashboardServer::run() {
  Impl& m = *impl_;
  if (m.options.autostart) {
    try {
      const std::optional<ScenarioEntry> entry = m.store.find(m.options.default_scenario);
      RunSpec spec;
      spec.scenario =
          std::make_shared<Scenario>(m.store.build(m.store.document(*entry), entry->path));
      spec.realtime_factor = m.options.default_realtime_factor;
      m.runs.start({spec});
    } catch (const std::exception& e) {
      std::cerr << "dtmpc serve: the default scenario did not start: " << e.what() << "\n";
    }
  }
  if (m.stop_requested) return true;
  const bool ok = m.http.listen_after_bind();
  m.http.stop_gate();  // after stop(): held connections closed, connection threads joined
  return ok;
}

void DashboardServer::stop() {
  Impl& m = *impl_;
  m.stop_requested = true;
  std::call_once(m.stopped, [&m] {
    const auto deadline = SteadyClock::now() + m.options.shutdown_grace;
    m.events->shutdown();  // SSE streams end: their connection threads return
    m.http.stop();         // the listening socket: no new connections
    if (m.port > 0) shutdown_accepted_connections(m.port);  // idle keep-alive waits end
    m.detached = m.runs.shutdown(deadline);
  });
}

int DashboardServer::port() const { return impl_->port; }
const ServerOptions& DashboardServer::options() const { return impl_->options; }
int DashboardServer::detached_runs() const { return impl_->detached; }
std::shared_ptr<SseBroadcaster> DashboardServer::events() const { return impl_->events; }
int DashboardServer::reserve_run_id() { return impl_->runs.reserve_id(); }

}  // namespace dtmpc::server
