#pragma once
// Internal to the dashboard server: what the route handlers share, and the
// JSON helpers of the API (errors are {"error": "...", "errors": [{"pointer",
// "message"}]}, bodies are parsed by the strict loader's parser).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

// glibc's <resolv.h>, included by httplib.h, defines `_res` as a macro; Eigen
// (through the dtmpc headers below) uses `_res` as a parameter name. dtmpc
// never touches the resolver state.
#undef _res

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/server/connection_gate.h"
#include "dtmpc/server/dashboard_server.h"
#include "dtmpc/server/run_manager.h"
#include "dtmpc/server/scenario_store.h"
#include "dtmpc/server/sse_broadcaster.h"
#include "dtmpc/server/static_files.h"

namespace dtmpc::server::internal {

struct ApiContext {
  const ServerOptions* options = nullptr;
  ScenarioStore* store = nullptr;
  RunManager* runs = nullptr;
  std::shared_ptr<SseBroadcaster> events;
  StaticFiles* files = nullptr;
  nlohmann::json backends;  ///< GET /api/info "backends"
  std::int64_t started_unix_ms = 0;
  std::function<GateStats()> gate_stats;  ///< the connection gate's counters (GET /api/stats)
};

/// A request the API refuses: status, message and optional pointer errors.
struct ApiError {
  int status = 400;
  std::string message;
  nlohmann::json errors = nlohmann::json::array();
};

void send_json(httplib::Response& res, int status, const nlohmann::json& body);
void send_error(httplib::Response& res, const ApiError& error);
/// 422 with the loader's pointer and reason.
ApiError scenario_error(const ScenarioError& e);

/// The request body parsed strictly (duplicate keys, depth, overflow); throws
/// ApiError 400 naming the syntax error.
nlohmann::json parse_body(const httplib::Request& req);

/// 422 naming `pointer` (a JSON pointer into the request body).
ApiError field_error(const std::string& pointer, const std::string& message);
/// Throws field_error unless `body` is an object whose keys are all in `accepted`.
void check_body_keys(const nlohmann::json& body, const std::vector<std::string>& accepted);

/// Registers every /api/ route, then the static file catch-all.
void register_scenario_routes(httplib::Server& http, ApiContext& ctx);
void register_run_routes(httplib::Server& http, ApiContext& ctx);
void register_event_stream(httplib::Server& http, ApiContext& ctx);
void register_static_routes(httplib::Server& http, ApiContext& ctx);

/// Wraps a handler: ApiError and ScenarioError become JSON responses,
/// anything else a 500 with its message.
httplib::Server::Handler guarded(
    std::function<void(const httplib::Request&, httplib::Response&)> handler);

}  // namespace dtmpc::server::internal
