// dtmpc serve — the browser dashboard (docs/dashboard.md): the page from
// web/dist, the REST API and the SSE stream, on 127.0.0.1:8080 by default,
// until SIGINT or SIGTERM.

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/server/dashboard_server.h"
#include "dtmpc/server/http_security.h"
#include "dtmpc/server/scenario_store.h"

#include "args.h"
#include "commands.h"
#include "serve_dds.h"
#include <pthread.h>

#ifndef DTMPC_WEB_DIST_DIR
#define DTMPC_WEB_DIST_DIR "web/dist"
#endif

namespace dtmpc::cli {
namespace {

std::string url_host(const std::string& address) {
  if (address.find(':') != std::string::npos) return "[" + address + "]";
  if (address == "0.0.0.0") return "127.0.0.1";
  return address;
}

}  // namespace

int serve_command(int argc, char** argv, int first) {
  ArgParser p("serve",
              "Serve the browser dashboard: live plans (scene, s-t diagram, weights, chance-\n"
              "constraint margins), the scenario editor, DT vs conventional and the backend race.\n"
              "Starts a run of SCENARIO (default: phantom_cleared) and serves until Ctrl-C\n"
              "(SIGINT) or SIGTERM. Only 127.0.0.1 unless --bind says otherwise.");
  p.positional("SCENARIO", "default scenario: a name from scenarios/ or the user directory", false);
  p.option("port", "PORT", "TCP port; 0 picks a free one (printed)", "8080");
  p.option("bind", "ADDRESS",
           "listen address (default 127.0.0.1); any other address exposes the dashboard to "
           "the network without authentication and prints a warning",
           "127.0.0.1");
  p.repeated("allow-host", "NAME",
             "with a non-loopback --bind: a host name the browser uses for this machine "
             "(IP addresses are always accepted then)");
  p.option("scenario-dir", "DIR",
           "user scenario directory (saved edits; default $XDG_DATA_HOME/dtmpc/scenarios or "
           "~/.local/share/dtmpc/scenarios)");
  p.option("web-dir", "DIR", "the built page (default: web/dist of the source tree)");
  p.flag("no-autostart", "do not start a run of SCENARIO at start-up");
  p.option("realtime-factor", "F",
           "simulated seconds per wall second of runs that do not set it (0: as fast as the "
           "solver goes)",
           "1");
  p.option("max-clients", "N", "simultaneous event streams (pages); more get 503", "16");
  p.option("max-runs", "N", "simultaneous runs; more get 429", "6");
  p.option("heartbeat-ms", "MS", "interval of SSE heartbeat comments (disconnect detection)",
           "1000");
  p.option("max-connections", "N", "open connections, all clients; more get 503", "256");
  p.option("max-connections-per-client", "N", "open connections from one address; more get 503",
           "128");
  p.option("request-deadline-ms", "MS",
           "a request's headers and body must have arrived within MS of the connection (or of "
           "its first byte on a kept-alive one); else 408",
           "5000");
  p.option("keep-alive-ms", "MS", "an idle kept-alive connection is closed after MS", "5000");
  p.option("keep-alive-requests", "N", "requests per connection (the last says close)", "100");
  p.option("run-for", "S", "stop after S seconds, as on SIGTERM (default: until a signal)");
  add_serve_dds_options(p);
  if (!p.parse(argc, argv, first)) return 0;

  server::ServerOptions o;
  o.bind_address = p.get("bind");
  o.port = p.get_int("port");
  if (o.port < 0 || o.port > 65535) throw UsageError("--port must be in 0..65535");
  o.allowed_hosts = p.all("allow-host");
  o.web_dir = p.maybe("web-dir").value_or(DTMPC_WEB_DIST_DIR);
  o.builtin_scenario_dir = scenario_directory();
  o.user_scenario_dir = p.maybe("scenario-dir").value_or(server::default_user_scenario_dir());
  o.default_scenario = p.maybe("SCENARIO").value_or("phantom_cleared");
  o.autostart = !p.has("no-autostart");
  o.default_realtime_factor = p.get_double("realtime-factor");
  if (!(o.default_realtime_factor >= 0.0)) throw UsageError("--realtime-factor must be >= 0");
  const int clients = p.get_int("max-clients"), runs = p.get_int("max-runs");
  const int heartbeat = p.get_int("heartbeat-ms");
  if (clients < 1 || clients > 256) throw UsageError("--max-clients must be in 1..256");
  if (runs < 1 || runs > 64) throw UsageError("--max-runs must be in 1..64");
  if (heartbeat < 10 || heartbeat > 60000) throw UsageError("--heartbeat-ms must be in 10..60000");
  o.max_sse_clients = static_cast<std::size_t>(clients);
  o.runs.max_active_runs = static_cast<std::size_t>(runs);
  o.heartbeat = std::chrono::milliseconds(heartbeat);
  const int conns = p.get_int("max-connections"),
            per_client = p.get_int("max-connections-per-client");
  const int deadline = p.get_int("request-deadline-ms"), keep_ms = p.get_int("keep-alive-ms");
  const int keep_n = p.get_int("keep-alive-requests");
  if (conns < 1 || conns > 900) throw UsageError("--max-connections must be in 1..900");
  if (per_client < 1 || per_client > conns) {
    throw UsageError("--max-connections-per-client must be in 1..--max-connections");
  }
  if (deadline < 100 || deadline > 600000) {
    throw UsageError("--request-deadline-ms must be in 100..600000");
  }
  if (keep_ms < 0 || keep_ms > 600000) throw UsageError("--keep-alive-ms must be in 0..600000");
  if (keep_n < 1 || keep_n > 100000) throw UsageError("--keep-alive-requests must be in 1..100000");
  o.gate.max_connections = static_cast<std::size_t>(conns);
  o.gate.max_connections_per_client = static_cast<std::size_t>(per_client);
  o.gate.request_deadline = std::chrono::milliseconds(deadline);
  o.gate.keep_alive_timeout = std::chrono::milliseconds(keep_ms);
  o.gate.keep_alive_max_requests = keep_n;
  // With --dds, SCENARIO is the scenario of the nodes watched (a name or a .json path, as for
  // `dtmpc node`) and no local run starts.
  const std::shared_ptr<const Scenario> wire_scenario = serve_dds_scenario(p, &o);
  const double run_for_s = p.maybe("run-for") ? p.get_double("run-for") : 0.0;
  if (p.maybe("run-for") && !(run_for_s > 0.0 && run_for_s < 1e9)) {
    throw UsageError("--run-for must be a positive number of seconds");
  }
  if (!server::ScenarioStore::valid_name(o.default_scenario)) {
    throw UsageError("SCENARIO must be a scenario name (see scenarios/), got '" +
                     o.default_scenario + "'");
  }

  // Signals go to one waiting thread: block them before any thread exists
  // (every thread inherits the mask). A write to a closed socket must be an
  // error, never SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  server::DashboardServer dashboard(o);
  const int port = dashboard.bind();
  std::unique_ptr<WireRuns> wire;
  if (wire_scenario)
    wire = std::make_unique<WireRuns>(dashboard, wire_scenario, serve_dds_domain(p));
  if (!server::is_loopback_address(o.bind_address)) {
    std::cerr << "dtmpc serve: WARNING: listening on " << o.bind_address
              << ": anyone who can reach this address can start runs and save scenarios "
                 "(there is no authentication)\n";
  }
  std::cout << "dtmpc serve: http://" << url_host(o.bind_address) << ":" << port << "/\n"
            << "  scenarios: " << o.builtin_scenario_dir << " (built-in), " << o.user_scenario_dir
            << " (saved)\n"
            << "  page:      " << o.web_dir << "\n"
            << "  serving until Ctrl-C\n"
            << std::flush;

  std::thread waiter([&] {
    int sig = 0;
    if (run_for_s > 0.0) {
      timespec limit{};
      limit.tv_sec = static_cast<time_t>(run_for_s);
      limit.tv_nsec = static_cast<long>((run_for_s - static_cast<double>(limit.tv_sec)) * 1e9);
      sig = sigtimedwait(&stop_signals, nullptr, &limit);
    } else {
      sigwait(&stop_signals, &sig);
    }
    std::cout << "dtmpc serve: "
              << (sig == SIGINT    ? "SIGINT"
                  : sig == SIGTERM ? "SIGTERM"
                                   : "--run-for elapsed")
              << ", stopping\n"
              << std::flush;
    dashboard.stop();
  });
  const bool ok = dashboard.run();
  if (!ok) {
    // Listening failed: wake the waiter so it can be joined (it sigwait()s for SIGTERM, which
    // ends its wait, not the thread).
    pthread_kill(waiter.native_handle(), SIGTERM);  // NOLINT(bugprone-bad-signal-to-kill-thread)
  }
  waiter.join();
  wire.reset();
  const int detached = dashboard.detached_runs();
  std::cout << "dtmpc serve: stopped\n" << std::flush;
  if (detached > 0) {
    // A run still inside a solve keeps its thread; end the process without
    // running destructors under it (nothing is left unwritten: saves are
    // synchronous and atomic).
    std::cerr << "dtmpc serve: " << detached << " run(s) were still solving; exiting\n";
    std::fflush(nullptr);
    std::_Exit(ok ? 0 : 1);
  }
  return ok ? 0 : 1;
}

}  // namespace dtmpc::cli
