// POST /api/runs, /api/compare, /api/race; GET /api/runs[/{id}[/log|/race|/scenario]];
// POST /api/runs/{id}/pause|resume|stop|edit (docs/dashboard.md, "REST API").
//
// A run request names a scenario or carries a document, and may set the
// planner, backend, model, configuration overrides ("dotted.key": value, as
// the CLI's --set), a label and the real-time factor. The choices are written
// into the document's "config" and the whole document goes through the
// strict loader, so every refusal names a JSON pointer into the request body.

#include <algorithm>
#include <map>

#include "dtmpc/runlog/run_log.h"

#include "api.h"

namespace dtmpc::server::internal {
namespace {

/// Largest duration and horizon a dashboard run may have: an edit from a
/// browser tab must not tie up the planner for hours.
constexpr double kMaxDurationS = 300.0;
constexpr int kMaxNumSteps = 400;

struct Prepared {
  nlohmann::json document;
  std::string name;   ///< scenario name (for the label)
  std::string label;  ///< from the request, may be empty
  std::string base;   ///< pointer prefix of the document in the body ("/document" or "")
  std::string file;   ///< the named scenario's file ("NAME.json", "NAME.xml"), errors name it
  double realtime_factor = 1.0;
  /// Pointer into the document of each applied choice -> its pointer in the body.
  std::map<std::string, std::string> origin;
};

std::string get_string(const nlohmann::json& body, const char* key) {
  const nlohmann::json& v = body.at(key);
  if (!v.is_string()) throw field_error(std::string("/") + key, "expected a string");
  return v.get<std::string>();
}

void set_config(Prepared& p, const std::string& dotted, const nlohmann::json& value,
                const std::string& body_pointer) {
  std::vector<std::string> keys;
  size_t start = 0;
  while (start <= dotted.size()) {
    const size_t dot = std::min(dotted.find('.', start), dotted.size());
    keys.push_back(dotted.substr(start, dot - start));
    start = dot + 1;
  }
  for (const std::string& k : keys) {
    if (k.empty()) throw field_error(body_pointer, "malformed key '" + dotted + "'");
  }
  // The top-level "duration_s" wins over config.loop.duration_s (loader layering).
  if (dotted == "loop.duration_s" && p.document.contains("duration_s")) {
    p.document["duration_s"] = value;
    p.origin["/duration_s"] = body_pointer;
    return;
  }
  if (!p.document.contains("config")) p.document["config"] = nlohmann::json::object();
  nlohmann::json* node = &p.document["config"];
  std::string pointer = "/config";
  for (size_t i = 0; i < keys.size(); ++i) {
    if (!node->is_object()) throw field_error(body_pointer, "'" + dotted + "' is not a key");
    pointer += "/" + keys[i];
    node = &(*node)[keys[i]];
    if (i + 1 < keys.size() && node->is_null()) *node = nlohmann::json::object();
  }
  *node = value;
  p.origin[pointer] = body_pointer;
}

/// Reads the fields common to /api/runs, /api/compare and /api/race.
Prepared prepare(const ApiContext& ctx, const nlohmann::json& body) {
  Prepared p;
  const bool named = body.contains("scenario"), inline_doc = body.contains("document");
  if (named == inline_doc) {
    throw field_error(named ? "/document" : "/scenario",
                      "give exactly one of \"scenario\" (a name) and \"document\"");
  }
  if (named) {
    p.name = get_string(body, "scenario");
    if (!ScenarioStore::valid_name(p.name)) throw field_error("/scenario", "invalid name");
    const std::optional<ScenarioEntry> entry = ctx.store->find(p.name);
    if (!entry) throw field_error("/scenario", "no scenario named '" + p.name + "'");
    p.document = ctx.store->document(*entry);  // a CommonRoad file: its conversion
    p.file = ScenarioStore::file_label(*entry);
  } else {
    p.document = body.at("document");
    if (!p.document.is_object()) throw field_error("/document", "expected a JSON object");
    p.base = "/document";
    const auto name = p.document.find("name");
    p.name = name != p.document.end() && name->is_string() ? name->get<std::string>() : "edited";
  }
  if (body.contains("label")) p.label = get_string(body, "label");
  p.realtime_factor = ctx.options->default_realtime_factor;
  if (body.contains("realtime_factor")) {
    const nlohmann::json& f = body["realtime_factor"];
    if (!f.is_number() || !(f.get<double>() >= 0.0) || f.get<double>() > 100.0) {
      throw field_error("/realtime_factor",
                        "expected a number in [0, 100] (0: as fast as possible)");
    }
    p.realtime_factor = f.get<double>();
  }
  if (body.contains("model")) set_config(p, "loop.planner_model", body["model"], "/model");
  if (body.contains("overrides")) {
    const nlohmann::json& o = body["overrides"];
    if (!o.is_object())
      throw field_error("/overrides", "expected an object of \"dotted.key\": value");
    for (const auto& [key, value] : o.items()) set_config(p, key, value, "/overrides/" + key);
  }
  return p;
}

void check_backend(const ApiContext& ctx, const std::string& name, const std::string& pointer) {
  for (const nlohmann::json& b : ctx.backends) {
    if (b.at("name") != name) continue;
    if (!b.at("available").get<bool>()) {
      throw field_error(
          pointer, "backend '" + name + "' is not available: " + b.at("reason").get<std::string>());
    }
    return;
  }
  std::string names;
  for (const nlohmann::json& b : ctx.backends) {
    names += (names.empty() ? "" : ", ") + b.at("name").get<std::string>();
  }
  throw field_error(pointer, "unknown backend '" + name + "' (backends: " + names + ")");
}

/// Throws ScenarioError (document pointers) beyond the dashboard's run limits.
void check_run_limits(const Scenario& scenario) {
  const RunConfig& c = scenario.config;
  if (c.loop.duration_s > kMaxDurationS) {
    throw ScenarioError("request body", "/config/loop/duration_s",
                        "a dashboard run may last at most " + std::to_string(int(kMaxDurationS)) +
                            " s, got " + std::to_string(c.loop.duration_s));
  }
  if (c.ocp.num_steps > kMaxNumSteps) {
    throw ScenarioError("request body", "/config/horizon/num_steps",
                        "a dashboard run may have at most " + std::to_string(kMaxNumSteps) +
                            " support points, got " + std::to_string(c.ocp.num_steps));
  }
}

/// The validated scenario of `p` with `planner`/`backend` applied (empty:
/// the document's own). Loader errors are mapped to pointers into the body.
RunSpec build(const ApiContext& ctx, Prepared p, const std::string& kind,
              const std::string& planner, const std::string& planner_pointer,
              const std::string& backend, const std::string& backend_pointer) {
  if (!planner.empty()) set_config(p, "loop.planner", planner, planner_pointer);
  if (!backend.empty()) {
    check_backend(ctx, backend, backend_pointer);
    set_config(p, "loop.solver", backend, backend_pointer);
  }
  RunSpec spec;
  try {
    auto scenario = std::make_shared<Scenario>(
        ctx.store->build(p.document, p.base.empty() ? p.file : "request body"));
    check_run_limits(*scenario);
    spec.scenario = std::move(scenario);
  } catch (const ScenarioError& e) {
    ApiError err = scenario_error(e);
    for (auto& item : err.errors) {
      const std::string ptr = item["pointer"].get<std::string>();
      std::string mapped = p.base + ptr;
      for (const auto& [doc_ptr, body_ptr] : p.origin) {
        if (ptr == doc_ptr || ptr.rfind(doc_ptr + "/", 0) == 0) mapped = body_ptr;
      }
      item["pointer"] = mapped;
    }
    throw err;
  }
  spec.label = p.label;
  spec.kind = kind;
  spec.realtime_factor = p.realtime_factor;
  return spec;
}

int run_id(const httplib::Request& req) {
  const std::string text = req.matches[1];
  if (text.empty() || text.size() > 9) throw ApiError{404, "no run '" + text + "'"};
  return std::stoi(text);
}

/// POST /api/runs/{id}/edit: an edit from the current instant (run_manager.h).
nlohmann::json edit_run(const ApiContext& ctx, int id, const nlohmann::json& body) {
  check_body_keys(body, {"patch", "document", "undo"});
  const int forms =
      int(body.contains("patch")) + int(body.contains("document")) + int(body.contains("undo"));
  if (forms != 1) {
    throw field_error(body.contains("patch") ? "/document" : "/patch",
                      "give exactly one of \"patch\" (RFC 6902 operations on the run's scenario "
                      "document, GET /api/runs/{id}/scenario), \"document\" (the whole edited "
                      "scenario) and \"undo\": true");
  }
  RunManager::EditRequest request;
  std::string form = "undo";
  if (body.contains("patch")) {
    request.patch = body["patch"];
    form = "patch";
  } else if (body.contains("document")) {
    form = "document";
    const nlohmann::json& doc = body["document"];
    if (!doc.is_object()) throw field_error("/document", "expected a JSON object");
    try {
      request.edited = std::make_shared<Scenario>(ctx.store->build(doc, "request body"));
    } catch (const ScenarioError& e) {
      ApiError err = scenario_error(e);
      for (auto& item : err.errors)
        item["pointer"] = "/document" + item["pointer"].get<std::string>();
      throw err;
    }
  } else if (body["undo"] != true) {
    throw field_error("/undo", "expected true");
  } else {
    request.undo = true;
  }
  RunManager::EditAccepted accepted;
  try {
    accepted = ctx.runs->edit(id, std::move(request), check_run_limits);
  } catch (const RunManager::EditRefused& e) {
    throw ApiError{e.status, e.what()};
  } catch (const ScenarioError& e) {
    // prepare_edit names "/patch/<i>/..." of the patch itself; a document's or a limit's
    // pointer is into the document: "/document/..." of the body, or the patch operation that
    // wrote it
    ApiError err = scenario_error(e);
    for (auto& item : err.errors) {
      const std::string ptr = item["pointer"].get<std::string>();
      if (form == "document") {
        item["pointer"] = "/document" + ptr;
      } else if (form == "patch" && ptr.rfind("/patch", 0) != 0) {
        item["pointer"] = patch_pointer_of(body["patch"], ptr);
        item["message"] = ptr + ": " + item["message"].get<std::string>();
      }
    }
    throw err;
  }
  nlohmann::json out = {
      {"run_id", id},
      {"edit", accepted.edit},
      {"patch", accepted.patch},
      {"undo_of", accepted.undo_of ? nlohmann::json(*accepted.undo_of) : nlohmann::json()},
      {"applies", "at the run's next replan boundary (an `edit` event says when)"}};
  const nlohmann::json continuity = continuity_to_json(accepted.continuity);
  out["warm_start"] = continuity["warm_start"];
  out["pinned_inputs"] = continuity["pinned_inputs"];
  return out;
}

nlohmann::json started_json(const RunManager::Started& s) {
  nlohmann::json j = {{"run_ids", s.run_ids}, {"group", s.group}};
  if (s.run_ids.size() == 1) j["run_id"] = s.run_ids.front();
  return j;
}

}  // namespace

void register_run_routes(httplib::Server& http, ApiContext& ctx) {
  static const std::vector<std::string> kCommon = {"scenario",  "document", "model",
                                                   "overrides", "label",    "realtime_factor"};
  auto keys = [](std::vector<std::string> extra) {
    extra.insert(extra.end(), kCommon.begin(), kCommon.end());
    return extra;
  };

  http.Post(
      "/api/runs", guarded([&ctx, keys](const httplib::Request& req, httplib::Response& res) {
        const nlohmann::json body = parse_body(req);
        check_body_keys(body, keys({"planner", "backend", "replaces"}));
        const std::string planner = body.contains("planner") ? get_string(body, "planner") : "";
        const std::string backend = body.contains("backend") ? get_string(body, "backend") : "";
        // "replaces": a run to stop as this one starts (the editor's restart
        // with an edit; run_manager.h): only once the new run is valid
        std::optional<int> replaces;
        if (body.contains("replaces")) {
          const nlohmann::json& r = body["replaces"];
          if (!r.is_number_integer() || r.get<long long>() < 1 || r.get<long long>() > 999999999) {
            throw field_error("/replaces", "expected a run id (a positive integer)");
          }
          replaces = r.get<int>();
        }
        std::vector<RunSpec> specs;
        specs.push_back(
            build(ctx, prepare(ctx, body), "run", planner, "/planner", backend, "/backend"));
        send_json(res, 201, started_json(ctx.runs->start(std::move(specs), replaces)));
      }));

  http.Post(
      "/api/compare", guarded([&ctx, keys](const httplib::Request& req, httplib::Response& res) {
        const nlohmann::json body = parse_body(req);
        check_body_keys(body, keys({"backend"}));
        const std::string backend = body.contains("backend") ? get_string(body, "backend") : "";
        const Prepared p = prepare(ctx, body);
        std::vector<RunSpec> specs;
        for (const char* planner : {"dt", "conventional"}) {
          specs.push_back(build(ctx, p, "compare", planner, "/planner", backend, "/backend"));
          if (specs.back().label.empty()) {
            specs.back().label = p.name + " (" + planner + ")";
          } else {
            specs.back().label += std::string(" (") + planner + ")";
          }
        }
        send_json(res, 201, started_json(ctx.runs->start(std::move(specs))));
      }));

  http.Post(
      "/api/race", guarded([&ctx, keys](const httplib::Request& req, httplib::Response& res) {
        const nlohmann::json body = parse_body(req);
        check_body_keys(body, keys({"planner", "backends", "budget_mode", "time_budget_s"}));
        const std::string planner = body.contains("planner") ? get_string(body, "planner") : "";
        RaceOptions race;
        std::vector<std::string> names;  // the reference first
        if (body.contains("backends")) {
          const nlohmann::json& b = body["backends"];
          if (!b.is_array() || b.size() < 2 || b.size() > ctx.backends.size()) {
            throw field_error("/backends", "expected an array of 2 to " +
                                               std::to_string(ctx.backends.size()) +
                                               " backend names (the reference first)");
          }
          for (size_t i = 0; i < b.size(); ++i) {
            const std::string ptr = "/backends/" + std::to_string(i);
            if (!b[i].is_string()) throw field_error(ptr, "expected a backend name");
            const std::string name = b[i].get<std::string>();
            if (std::find(names.begin(), names.end(), name) != names.end()) {
              throw field_error(ptr, "backend '" + name + "' is listed twice");
            }
            check_backend(ctx, name, ptr);
            names.push_back(name);
          }
        } else {
          for (const nlohmann::json& b : ctx.backends) {
            if (b.at("available").get<bool>()) names.push_back(b.at("name").get<std::string>());
          }
          if (names.size() < 2) {
            throw field_error("/backends", "fewer than two backends are available in this build");
          }
        }
        race.reference = names.front();
        race.rivals.assign(names.begin() + 1, names.end());
        if (body.contains("time_budget_s")) {
          const nlohmann::json& t = body["time_budget_s"];
          if (!t.is_object()) {
            throw field_error("/time_budget_s", "expected an object of \"backend\": seconds");
          }
          for (const auto& [name, value] : t.items()) {
            const std::string ptr = "/time_budget_s/" + name;
            if (std::find(names.begin(), names.end(), name) == names.end()) {
              throw field_error(ptr, "backend '" + name + "' is not in the race");
            }
            if (!value.is_number() || !(value.get<double>() > 0.0) || value.get<double>() > 60.0) {
              throw field_error(ptr, "expected a budget in (0, 60] s");
            }
            race.time_budget_s[name] = value.get<double>();
          }
        }
        Prepared p = prepare(ctx, body);
        if (body.contains("budget_mode")) {
          set_config(p, "solver.budget_mode", body["budget_mode"], "/budget_mode");
        }
        RunSpec spec = build(ctx, p, "race", planner, "/planner", names.front(), "/backends");
        try {
          spec.race = std::make_shared<SolutionRace>(*spec.scenario, race);
        } catch (const std::invalid_argument& e) {
          throw field_error("/backends", e.what());
        }
        spec.scenario = std::make_shared<Scenario>(spec.race->loop_scenario());
        spec.label = (p.label.empty() ? p.name : p.label) + " (race)";
        std::vector<RunSpec> specs;
        specs.push_back(std::move(spec));
        nlohmann::json answer = started_json(ctx.runs->start(std::move(specs)));
        answer["backends"] = names;
        answer["reference"] = race.reference;
        send_json(res, 201, answer);
      }));

  http.Get("/api/runs", guarded([&ctx](const httplib::Request&, httplib::Response& res) {
             send_json(res, 200, ctx.runs->list());
           }));

  http.Get(R"(/api/runs/(\d+))",
           guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
             const int id = run_id(req);
             for (const nlohmann::json& r : ctx.runs->list()) {
               if (r.at("run_id") == id) return send_json(res, 200, r);
             }
             throw ApiError{404, "no run " + std::to_string(id)};
           }));

  http.Get(R"(/api/runs/(\d+)/log)",
           guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
             const int id = run_id(req);
             bool found = false;
             const std::optional<std::string> text = ctx.runs->log(id, &found);
             if (!found) throw ApiError{404, "no run " + std::to_string(id)};
             if (!text) {
               throw ApiError{409, "run " + std::to_string(id) +
                                       " has not ended; its log is written when it has "
                                       "finished or been stopped"};
             }
             res.status = 200;
             res.set_header("Cache-Control", "no-store");
             res.set_header("Content-Disposition",
                            "attachment; filename=\"dtmpc-run-" + std::to_string(id) + ".json\"");
             res.set_content(*text, "application/json");
           }));

  http.Post(R"(/api/runs/(\d+)/edit)",
            guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
              const int id = run_id(req);
              send_json(res, 202, edit_run(ctx, id, parse_body(req)));
            }));

  http.Get(R"(/api/runs/(\d+)/scenario)",
           guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
             const int id = run_id(req);
             const std::optional<nlohmann::json> doc = ctx.runs->edit_document(id);
             if (!doc) throw ApiError{404, "no run " + std::to_string(id)};
             send_json(res, 200, *doc);
           }));

  http.Get(R"(/api/runs/(\d+)/race)",
           guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
             const int id = run_id(req);
             bool found = false;
             const std::optional<nlohmann::json> race = ctx.runs->race(id, &found);
             if (!found) throw ApiError{404, "no run " + std::to_string(id)};
             if (!race) throw ApiError{404, "run " + std::to_string(id) + " is not a race"};
             send_json(res, 200, *race);
           }));

  http.Post(R"(/api/runs/(\d+)/(pause|resume|stop))",
            guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
              const int id = run_id(req);
              const std::string what = req.matches[2];
              const RunManager::Control c = what == "pause"    ? RunManager::Control::kPause
                                            : what == "resume" ? RunManager::Control::kResume
                                                               : RunManager::Control::kStop;
              switch (ctx.runs->control(id, c)) {
                case RunManager::ControlResult::kUnknown:
                  throw ApiError{404, "no run " + std::to_string(id)};
                case RunManager::ControlResult::kEnded:
                  throw ApiError{409, "run " + std::to_string(id) + " has ended; cannot " + what};
                case RunManager::ControlResult::kAlreadyEnded:
                  // idempotent: the run is already where a stop would take it
                  for (const nlohmann::json& r : ctx.runs->list()) {
                    if (r.at("run_id") == id) {
                      send_json(res, 200,
                                {{"run_id", id},
                                 {"requested", what},
                                 {"state", r.at("state")},
                                 {"already_ended", true}});
                      return;
                    }
                  }
                  throw ApiError{404, "no run " + std::to_string(id)};
                case RunManager::ControlResult::kOk:
                  send_json(res, 200, {{"run_id", id}, {"requested", what}});
                  return;
              }
            }));
}

}  // namespace dtmpc::server::internal
