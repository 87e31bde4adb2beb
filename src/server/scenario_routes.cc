// GET /api/info, GET /api/stats, GET /api/scenarios[/{name}], POST
// /api/validate, POST /api/scenarios/{name} (docs/dashboard.md, "REST API").

#include "dtmpc/core/version.h"
#include "dtmpc/runlog/run_log.h"

#include "api.h"

namespace dtmpc::server::internal {
namespace {

ScenarioEntry find_or_404(const ApiContext& ctx, const std::string& name) {
  if (!ScenarioStore::valid_name(name)) {
    throw ApiError{400, "invalid scenario name '" + name + "' (1-64 of A-Z a-z 0-9 _ -)"};
  }
  const std::optional<ScenarioEntry> entry = ctx.store->find(name);
  if (!entry) throw ApiError{404, "no scenario named '" + name + "'"};
  return *entry;
}

/// The connection gate's counters (connection_gate.h).
nlohmann::json gate_json(const ApiContext& ctx) {
  if (!ctx.gate_stats) return nullptr;
  const GateStats g = ctx.gate_stats();
  return {{"open", g.open},           {"held", g.held},           {"refused", g.refused},
          {"timed_out", g.timed_out}, {"oversized", g.oversized}, {"served", g.served}};
}

}  // namespace

void register_scenario_routes(httplib::Server& http, ApiContext& ctx) {
  http.Get("/api/info", guarded([&ctx](const httplib::Request&, httplib::Response& res) {
             const ServerOptions& o = *ctx.options;
             send_json(res, 200,
                       {{"version", kVersion},
                        {"schema", kRunLogSchema},
                        {"default_scenario", o.default_scenario},
                        {"backends", ctx.backends},
                        {"planners", {"dt", "conventional"}},
                        {"models", {"point_mass", "kinematic", "linear_kinematic", "dynamic"}},
                        {"user_scenario_dir", ctx.store->user_dir()},
                        {"started_unix_ms", ctx.started_unix_ms},
                        {"heartbeat_ms", o.heartbeat.count()},
                        {"limits",
                         {{"max_body_bytes", o.max_body_bytes},
                          {"max_sse_clients", o.max_sse_clients},
                          {"max_active_runs", o.runs.max_active_runs},
                          {"max_connections", o.gate.max_connections},
                          {"max_connections_per_client", o.gate.max_connections_per_client},
                          {"request_deadline_ms", o.gate.request_deadline.count()},
                          {"keep_alive_ms", o.gate.keep_alive_timeout.count()},
                          {"keep_alive_max_requests", o.gate.keep_alive_max_requests}}}});
           }));

  http.Get(
      "/api/stats", guarded([&ctx](const httplib::Request&, httplib::Response& res) {
        const BroadcasterStats s = ctx.events->stats();
        send_json(
            res, 200,
            {{"sse_clients", s.clients},
             {"last_event_id", s.last_id},
             {"history_events", s.history_events},
             {"history_bytes", s.history_bytes},
             {"refused_clients", s.refused},
             {"lagging_clients", s.lagging},
             {"disconnects", s.disconnects},
             {"active_runs", ctx.runs->active_runs()},
             {"latency_us",
              {{"samples", s.latency_samples},
               {"median", s.latency_median_us},
               {"p95", s.latency_p95_us},
               {"max", s.latency_max_us}}},
             {"queued_latency_us",
              {{"median", s.queued_median_us}, {"p95", s.queued_p95_us}, {"max", s.queued_max_us}}},
             {"connections", gate_json(ctx)}});
      }));

  // ?details=1: [{name, source, format}] instead of the names (the page's picker
  // marks CommonRoad files).
  http.Get(
      "/api/scenarios", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
        const bool details = req.get_param_value("details") == "1";
        nlohmann::json names = nlohmann::json::array();
        for (const ScenarioEntry& e : ctx.store->list()) {
          if (details) {
            nlohmann::json entry = {{"name", e.name}, {"source", e.source}, {"format", e.format}};
            if (!e.version.empty()) entry["version"] = e.version;
            names.push_back(std::move(entry));
          } else {
            names.push_back(e.name);
          }
        }
        send_json(res, 200, names);
      }));

  http.Get(R"(/api/scenarios/([^/]+))",
           guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
             const ScenarioEntry entry = find_or_404(ctx, req.matches[1]);
             std::vector<std::string> warnings;
             const nlohmann::json document = ctx.store->document(entry, &warnings);
             nlohmann::json body = {{"name", entry.name},
                                    {"source", entry.source},
                                    {"format", entry.format},
                                    {"file", ScenarioStore::file_label(entry)},
                                    {"document", document}};
             // a CommonRoad file's document is the importer's conversion
             if (entry.format == "commonroad") body["import_warnings"] = warnings;
             try {
               const Scenario s = ctx.store->build(document, ScenarioStore::file_label(entry));
               body["effective"] = {{"config", config_to_json(s.config)},
                                    {"world", world_to_json(s, s.config)}};
             } catch (const ScenarioError& e) {
               // A user file edited by hand may be invalid: show it with the reason.
               body["effective"] = nullptr;
               body["errors"] = {{{"pointer", e.path}, {"message", e.reason}}};
             }
             send_json(res, 200, body);
           }));

  http.Post("/api/validate", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
              const nlohmann::json document = parse_body(req);
              try {
                (void)ctx.store->build(document, "request body");
              } catch (const ScenarioError& e) {
                send_json(res, 422,
                          {{"ok", false},
                           {"error", e.what()},
                           {"errors", {{{"pointer", e.path}, {"message", e.reason}}}}});
                return;
              }
              send_json(res, 200, {{"ok", true}});
            }));

  http.Post(
      R"(/api/scenarios/([^/]+))",
      guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
        const std::string name = req.matches[1];
        if (!ScenarioStore::valid_name(name)) {
          throw ApiError{400, "invalid scenario name '" + name + "' (1-64 of A-Z a-z 0-9 _ -)"};
        }
        const nlohmann::json body = parse_body(req);
        check_body_keys(body, {"document", "overwrite"});
        if (!body.contains("document")) throw field_error("/document", "missing");
        bool overwrite = false;
        if (body.contains("overwrite")) {
          if (!body["overwrite"].is_boolean()) {
            throw field_error("/overwrite", "expected true or false");
          }
          overwrite = body["overwrite"].get<bool>();
        }
        SaveOutcome outcome;
        try {
          outcome = ctx.store->save(name, body["document"], overwrite);
        } catch (const ScenarioError& e) {
          ApiError err = scenario_error(e);
          // The loader's pointers are into the document: prefix its place in the body.
          for (auto& item : err.errors) {
            item["pointer"] = "/document" + item["pointer"].get<std::string>();
          }
          throw err;
        }
        const std::string path = ctx.store->user_dir() + "/" + name + ".json";
        switch (outcome) {
          case SaveOutcome::kBuiltinName:
            throw ApiError{409, "'" + name + "' is a built-in scenario; save under another name"};
          case SaveOutcome::kExists:
            throw ApiError{409, "a user scenario '" + name +
                                    "' exists; send \"overwrite\": true to replace it"};
          case SaveOutcome::kCreated:
          case SaveOutcome::kReplaced:
            send_json(
                res, 201,
                {{"name", name}, {"path", path}, {"replaced", outcome == SaveOutcome::kReplaced}});
            return;
        }
      }));
}

}  // namespace dtmpc::server::internal
