// The REST API of `dtmpc serve`: validation with the strict loader (200 /
// 422 with JSON pointer and reason), saving (201, 409 without overwrite,
// atomic, loadable by the CLI's loader), runs with pause/resume/stop, the
// DT-vs-conventional pair and the backend race (every available backend
// solving the reference loop's problems), and the run log endpoint
// (identical to what `dtmpc run --out` writes).

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

nlohmann::json scenario_file(const std::string& name) {
  std::ifstream in(std::string(DTMPC_SOURCE_DIR) + "/scenarios/" + name + ".json");
  return nlohmann::json::parse(in);
}

class ServerApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    user_ = new TempDir("api");
    server_ = new ServerProcess(
        {"--no-autostart", "--scenario-dir", user_->str(), "--realtime-factor", "0"});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete user_;
  }
  /// Polls GET /api/runs/{id} until its state is one of `states`.
  static nlohmann::json wait_for_state(int id, const std::set<std::string>& states) {
    nlohmann::json run;
    eventually(
        [&] {
          run = get_json(*server_, "/api/runs/" + std::to_string(id));
          return states.count(run.at("state").get<std::string>()) > 0;
        },
        std::chrono::seconds(120));
    return run;
  }
  static TempDir* user_;
  static ServerProcess* server_;
};
TempDir* ServerApiTest::user_ = nullptr;
ServerProcess* ServerApiTest::server_ = nullptr;

TEST_F(ServerApiTest, InfoListsBackendsPlannersAndModels) {
  const nlohmann::json info = get_json(*server_, "/api/info");
  EXPECT_EQ(info.at("default_scenario"), "phantom_cleared");
  std::set<std::string> names;
  for (const nlohmann::json& b : info.at("backends")) {
    names.insert(b.at("name").get<std::string>());
    EXPECT_TRUE(b.contains("available") && b.contains("reason") && b.contains("description"));
  }
  EXPECT_EQ(names, (std::set<std::string>{"ipopt", "slsqp", "ceres", "riccati_ipm"}));
  EXPECT_EQ(info.at("planners"), (nlohmann::json{"dt", "conventional"}));
  EXPECT_EQ(info.at("user_scenario_dir"), user_->str());
  const nlohmann::json names_list = get_json(*server_, "/api/scenarios");
  ASSERT_TRUE(names_list.is_array());
  EXPECT_NE(std::find(names_list.begin(), names_list.end(), "phantom_cleared"), names_list.end());
}

TEST_F(ServerApiTest, ScenarioComesWithItsEffectiveConfigAndWorld) {
  const nlohmann::json s = get_json(*server_, "/api/scenarios/phantom_cleared");
  EXPECT_EQ(s.at("source"), "builtin");
  EXPECT_EQ(s.at("document"), scenario_file("phantom_cleared"));
  // phantom_cleared sets k = 4; the defaults give N = 60.
  EXPECT_EQ(s.at("effective").at("config").at("horizon").at("pinned_steps"), 4);
  EXPECT_EQ(s.at("effective").at("world").at("num_steps"), 60);
  httplib::Client c = server_->client();
  EXPECT_EQ(c.Get("/api/scenarios/no_such")->status, 404);
  EXPECT_EQ(c.Get("/api/scenarios/..%2fdefaults")->status, 404);
  EXPECT_EQ(c.Get("/api/scenarios/defaults")->status, 404);  // not a scenario
  EXPECT_EQ(c.Get("/api/scenarios/a.b")->status, 400);
}

TEST_F(ServerApiTest, CommonRoadFilesAreScenariosAsTheirConversion) {
  const std::string name = "ZAM_Tutorial-1_1_T-1";
  const nlohmann::json names = get_json(*server_, "/api/scenarios");
  EXPECT_NE(std::find(names.begin(), names.end(), name), names.end());
  const nlohmann::json details = get_json(*server_, "/api/scenarios?details=1");
  std::set<std::string> commonroad, versions;
  for (const nlohmann::json& e : details) {
    if (e.at("format") != "commonroad") continue;
    commonroad.insert(e.at("name").get<std::string>());
    versions.insert(e.at("version").get<std::string>());
  }
  // Both formats are offered, each labelled with its version.
  EXPECT_EQ(versions, (std::set<std::string>{"2018b", "2020a"}));
  std::set<std::string> files;
  for (const auto& f :
       fs::directory_iterator(std::string(DTMPC_SOURCE_DIR) + "/scenarios/commonroad")) {
    if (f.path().extension() == ".xml") files.insert(f.path().stem().string());
  }
  EXPECT_EQ(commonroad, files);

  const nlohmann::json s = get_json(*server_, "/api/scenarios/" + name);
  EXPECT_EQ(s.at("format"), "commonroad");
  EXPECT_EQ(s.at("file"), name + ".xml");
  ASSERT_TRUE(s.at("import_warnings").is_array());
  // the importer's JSON document: it validates like any edit, its world is the file's
  const nlohmann::json& doc = s.at("document");
  EXPECT_TRUE(doc.contains("commonroad")) << doc.dump().substr(0, 300);
  EXPECT_EQ(post_json(*server_, "/api/validate", doc)->status, 200);
  EXPECT_EQ(s.at("effective").at("world").at("agents").size(), doc.at("agents").size());

  // a run of the named file plans its conversion
  httplib::Result r = post_json(*server_, "/api/runs", {{"scenario", name}});
  ASSERT_EQ(r->status, 201) << r->body;
  const int id = nlohmann::json::parse(r->body).at("run_id").get<int>();
  EXPECT_EQ(wait_for_state(id, {"finished", "failed", "stopped"}).at("state"), "finished");

  // a user .xml that does not import is named with its reason, not a 500
  { std::ofstream(user_->path() / "broken_cr.xml") << "<commonRoad><oops/>"; }
  httplib::Client c = server_->client();
  httplib::Result bad = c.Get("/api/scenarios/broken_cr");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422) << bad->body;
  EXPECT_NE(bad->body.find("broken_cr.xml"), std::string::npos) << bad->body;
  fs::remove(user_->path() / "broken_cr.xml");
}

TEST_F(ServerApiTest, ValidateAnswers200Or422WithPointer) {
  nlohmann::json doc = scenario_file("phantom_cleared");
  httplib::Result ok = post_json(*server_, "/api/validate", doc);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(nlohmann::json::parse(ok->body), (nlohmann::json{{"ok", true}}));

  doc["config"]["sensor"] = {{"sigma_position_m", -0.5}};
  const httplib::Result bad = post_json(*server_, "/api/validate", doc);
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422);
  const nlohmann::json body = nlohmann::json::parse(bad->body);
  ASSERT_EQ(body.at("errors").size(), 1u);
  EXPECT_EQ(body.at("errors")[0].at("pointer"), "/config/sensor/sigma_position_m");
  EXPECT_NE(body.at("errors")[0].at("message").get<std::string>().find("negative sigma"),
            std::string::npos)
      << body;

  nlohmann::json unknown = scenario_file("phantom_cleared");
  unknown["agents"][0]["existance_probability"] = 0.5;
  const nlohmann::json u =
      nlohmann::json::parse(post_json(*server_, "/api/validate", unknown)->body);
  EXPECT_EQ(u.at("errors")[0].at("pointer"), "/agents/0/existance_probability");
}

TEST_F(ServerApiTest, SaveIsAtomicAndNeverOverwritesSilently) {
  const nlohmann::json doc = scenario_file("follow_drive");
  const fs::path file = user_->path() / "my_follow.json";
  httplib::Result r = post_json(*server_, "/api/scenarios/my_follow", {{"document", doc}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(file)), doc);
  const auto written = fs::last_write_time(file);

  nlohmann::json changed = doc;
  changed["duration_s"] = 3.0;
  r = post_json(*server_, "/api/scenarios/my_follow", {{"document", changed}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(r->body.find("overwrite"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(file)), doc);
  EXPECT_EQ(fs::last_write_time(file), written);

  // An invalid document is refused with its pointer inside the body; nothing changes.
  nlohmann::json invalid = changed;
  invalid["agents"][0]["speed_mps"] = "fast";
  r = post_json(*server_, "/api/scenarios/my_follow", {{"document", invalid}, {"overwrite", true}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_EQ(nlohmann::json::parse(r->body).at("errors")[0].at("pointer"),
            "/document/agents/0/speed_mps");
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(file)), doc);

  r = post_json(*server_, "/api/scenarios/my_follow", {{"document", changed}, {"overwrite", true}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201);
  EXPECT_TRUE(nlohmann::json::parse(r->body).at("replaced").get<bool>());
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(file)), changed);

  // Built-in names are not saved over; bad names never reach the file system.
  r = post_json(*server_, "/api/scenarios/phantom_cleared", {{"document", doc}});
  EXPECT_EQ(r->status, 409);
  EXPECT_EQ(post_json(*server_, "/api/scenarios/a.b", {{"document", doc}})->status, 400);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(user_->path())) ++entries;
  EXPECT_EQ(entries, 1) << "only my_follow.json, no temporary files";

  // The saved scenario is listed and runs like a built-in one.
  const nlohmann::json listed = get_json(*server_, "/api/scenarios/my_follow");
  EXPECT_EQ(listed.at("source"), "user");
  EXPECT_EQ(listed.at("document"), changed);
}

TEST_F(ServerApiTest, RunRequestsAreValidatedWithPointers) {
  auto status_and_pointer = [&](const nlohmann::json& body) {
    const httplib::Result r = post_json(*server_, "/api/runs", body);
    const nlohmann::json j = nlohmann::json::parse(r->body);
    return std::pair{r->status, j.contains("errors") ? j["errors"][0]["pointer"].get<std::string>()
                                                     : std::string("-")};
  };
  EXPECT_EQ(status_and_pointer({{"scenario", "phantom_cleared"}, {"planner", "greedy"}}),
            (std::pair{422, std::string("/planner")}));
  EXPECT_EQ(status_and_pointer({{"scenario", "phantom_cleared"}, {"backend", "osqp"}}),
            (std::pair{422, std::string("/backend")}));
  EXPECT_EQ(status_and_pointer(
                {{"scenario", "phantom_cleared"}, {"overrides", {{"sensor.range_mm", 3}}}}),
            (std::pair{422, std::string("/overrides/sensor.range_mm")}));
  EXPECT_EQ(status_and_pointer({{"scenario", "phantom_cleared"}, {"color", "red"}}),
            (std::pair{422, std::string("/color")}));
  EXPECT_EQ(status_and_pointer({{"scenario", "nope"}}), (std::pair{422, std::string("/scenario")}));
  nlohmann::json doc = scenario_file("phantom_cleared");
  doc["agents"][0]["existence_probability"] = 1.5;
  EXPECT_EQ(status_and_pointer({{"document", doc}}),
            (std::pair{422, std::string("/document/agents/0/existence_probability")}));
  doc = scenario_file("phantom_cleared");
  doc["duration_s"] = 1e6;
  EXPECT_EQ(status_and_pointer({{"document", doc}}).first, 422);
}

TEST_F(ServerApiTest, AnEditReplacesTheRunningRunOnlyWhenValid) {
  // the editor's restart: the old run (real time, so still running) is
  // stopped by the request that starts its replacement, not before
  httplib::Result r =
      post_json(*server_, "/api/runs", {{"scenario", "phantom_cleared"}, {"realtime_factor", 1}});
  ASSERT_EQ(r->status, 201) << r->body;
  const int old_id = nlohmann::json::parse(r->body).at("run_id");
  nlohmann::json bad = scenario_file("phantom_cleared");
  bad["agents"][0]["existence_probability"] = 1.5;
  r = post_json(*server_, "/api/runs", {{"document", bad}, {"replaces", old_id}});
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(get_json(*server_, "/api/runs/" + std::to_string(old_id)).at("state"), "running");
  r = post_json(*server_, "/api/runs", {{"scenario", "phantom_cleared"}, {"replaces", "one"}});
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(r->body.find("/replaces"), std::string::npos) << r->body;

  r = post_json(*server_, "/api/runs",
                {{"scenario", "phantom_cleared"}, {"replaces", old_id}, {"realtime_factor", 0}});
  ASSERT_EQ(r->status, 201) << r->body;
  const int new_id = nlohmann::json::parse(r->body).at("run_id");
  EXPECT_EQ(wait_for_state(old_id, {"finished", "failed", "stopped"}).at("state"), "stopped");
  const nlohmann::json run = wait_for_state(new_id, {"finished", "failed", "stopped"});
  EXPECT_EQ(run.at("state"), "finished") << run;
  EXPECT_EQ(run.at("replans"), 10);  // phantom_cleared: 4 s, k t_s = 0.4 s
  // replacing a run that has ended changes nothing
  r = post_json(*server_, "/api/runs",
                {{"scenario", "phantom_cleared"},
                 {"replaces", old_id},
                 {"realtime_factor", 0},
                 {"overrides", {{"loop.duration_s", 0.8}}}});
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(
      wait_for_state(nlohmann::json::parse(r->body).at("run_id"), {"finished", "failed", "stopped"})
          .at("state"),
      "finished");
}

TEST_F(ServerApiTest, RunEndsWithTheLogOfDtmpcRun) {
  const httplib::Result r = post_json(*server_, "/api/runs",
                                      {{"scenario", "phantom_cleared"},
                                       {"overrides", {{"loop.duration_s", 1.2}}},
                                       {"label", "short"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const int id = nlohmann::json::parse(r->body).at("run_id");
  const nlohmann::json run = wait_for_state(id, {"finished", "failed", "stopped"});
  EXPECT_EQ(run.at("state"), "finished") << run;
  EXPECT_EQ(run.at("label"), "short");
  EXPECT_EQ(run.at("replans"), 3);
  httplib::Client c = server_->client();
  const httplib::Result log = c.Get(("/api/runs/" + std::to_string(id) + "/log").c_str());
  ASSERT_TRUE(log);
  ASSERT_EQ(log->status, 200);
  const nlohmann::json j = nlohmann::json::parse(log->body);
  EXPECT_EQ(j.at("schema"), "dtmpc.run/2");
  EXPECT_EQ(j.at("steps").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("config").at("loop").at("duration_s").get<double>(), 1.2);
  // The same text as `dtmpc run --out` (same seed, same planner): compare
  // everything but the timing-dependent solver fields.
  const TempDir out("runout");
  const std::string file = (out.path() / "log.json").string();
  const std::string cmd = std::string(DTMPC_BINARY) +
                          " run phantom_cleared --set loop.duration_s=1.2 --quiet --out " + file +
                          " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  nlohmann::json cli = nlohmann::json::parse(std::ifstream(file));
  nlohmann::json srv = j;
  for (nlohmann::json* log_json : {&cli, &srv}) {
    log_json->erase("summary");
    for (nlohmann::json& step : (*log_json)["steps"]) step.erase("solver");
  }
  EXPECT_EQ(cli.at("world"), srv.at("world"));
  EXPECT_EQ(cli.at("config"), srv.at("config"));
  EXPECT_EQ(cli.at("steps").size(), srv.at("steps").size());
  EXPECT_EQ(cli.at("steps")[0].at("perception"), srv.at("steps")[0].at("perception"));
  EXPECT_EQ(cli.at("steps")[0].at("truth"), srv.at("steps")[0].at("truth"));
}

/// s_shape_free with a static 1 m box beyond the sensor's range, in the iterations budget.
nlohmann::json box_document() {
  nlohmann::json doc = scenario_file("s_shape_free");
  doc["duration_s"] = 8.0;
  doc["config"]["solver"] = {{"budget_mode", "iterations"}, {"time_budget_s", 2.0}};
  doc["agents"] = nlohmann::json::array({{{"id", "box"},
                                          {"route", "s_road"},
                                          {"s_m", 150.0},
                                          {"d_m", 0.8},
                                          {"speed_mps", 0.0},
                                          {"length_m", 1.0},
                                          {"width_m", 1.0},
                                          {"behavior", {{"type", "static"}}}}});
  return doc;
}

TEST_F(ServerApiTest, AnEditAppliesFromTheCurrentInstantAndABadOneChangesNothing) {
  httplib::Result r =
      post_json(*server_, "/api/runs", {{"document", box_document()}, {"realtime_factor", 1.0}});
  ASSERT_EQ(r->status, 201) << r->body;
  const int id = nlohmann::json::parse(r->body).at("run_id");
  const std::string base = "/api/runs/" + std::to_string(id);
  ASSERT_TRUE(eventually([&] { return get_json(*server_, base).at("replans") >= 3; },
                         std::chrono::seconds(60)));
  const nlohmann::json before = get_json(*server_, base + "/scenario");
  EXPECT_EQ(before.at("edits_accepted"), 0);
  auto edit = [&](const nlohmann::json& body) { return post_json(*server_, base + "/edit", body); };
  auto error_at = [](const httplib::Result& res) {
    return nlohmann::json::parse(res->body).at("errors").at(0);
  };
  // Refused, each naming the field: a value the loader rejects, a path that does not exist, an
  // unknown operation, what the current instant cannot take, a bad whole document, two forms.
  r = edit({{"patch",
             {{{"op", "replace"}, {"path", "/agents/0/existence_probability"}, {"value", 1.5}}}}});
  ASSERT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_at(r).at("pointer"), "/patch/0/value");
  EXPECT_NE(error_at(r).at("message").get<std::string>().find(
                "/agents/0/existence_probability: must be a probability in [0, 1]"),
            std::string::npos)
      << r->body;
  r = edit({{"patch", {{{"op", "replace"}, {"path", "/agents/3/s_m"}, {"value", 1}}}}});
  ASSERT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_at(r).at("pointer"), "/patch/0/path");
  r = edit({{"patch", {{{"op", "swap"}, {"path", "/agents/0/s_m"}}}}});
  ASSERT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_at(r).at("pointer"), "/patch/0/op");
  r = edit({{"patch", {{{"op", "replace"}, {"path", "/ego/speed_mps"}, {"value", 3}}}}});
  ASSERT_EQ(r->status, 422) << r->body;
  EXPECT_NE(r->body.find("/ego/speed_mps: cannot change from the current instant"),
            std::string::npos)
      << r->body;
  nlohmann::json bad = box_document();
  bad["agents"][0]["width_m"] = -1;
  r = edit({{"document", bad}});
  ASSERT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_at(r).at("pointer"), "/document/agents/0/width_m");
  r = edit({{"document", box_document()}, {"undo", true}});
  EXPECT_EQ(r->status, 422) << r->body;
  // A misspelt key of the request body: the strict JSON key check, naming and correcting it.
  r = edit({{"patc", nlohmann::json::array()}});
  ASSERT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_at(r).at("pointer"), "/patc");
  EXPECT_EQ(error_at(r).at("message"),
            "unknown key \"patc\" (did you mean \"patch\"?); accepted keys: document, patch, undo");
  r = edit({{"undo", true}});
  EXPECT_EQ(r->status, 409) << r->body;
  EXPECT_EQ(post_json(*server_, "/api/runs/99999/edit", {{"undo", true}})->status, 404);
  // Nothing was lost: the run goes on, its document and edits are unchanged.
  nlohmann::json now = get_json(*server_, base);
  EXPECT_EQ(now.at("state"), "running");
  EXPECT_EQ(now.at("edits"), 0);
  EXPECT_EQ(get_json(*server_, base + "/scenario").at("document"), before.at("document"));

  // The box 15 m in front of the ego's current position (a whole document: the editor's form),
  // then an undo.
  const double ego_s = now.at("t_s").get<double>() * 7.0 + 5.0;  // about; the patch is checked
  nlohmann::json moved = box_document();
  moved["agents"][0]["s_m"] = ego_s + 15.0;
  r = edit({{"document", moved}});
  ASSERT_EQ(r->status, 202) << r->body;
  nlohmann::json accepted = nlohmann::json::parse(r->body);
  EXPECT_EQ(accepted.at("edit"), 0);
  EXPECT_EQ(accepted.at("warm_start").at("kept"), true);
  EXPECT_EQ(accepted.at("pinned_inputs").at("kept"), true);
  ASSERT_EQ(accepted.at("patch").size(), 1u) << accepted.at("patch");
  EXPECT_EQ(accepted.at("patch")[0].at("path"), "/agents/0/s_m");
  ASSERT_TRUE(eventually([&] { return get_json(*server_, base).at("edits") == 1; },
                         std::chrono::seconds(30)));
  r = edit(
      {{"patch", {{{"op", "replace"}, {"path", "/config/horizon/num_steps"}, {"value", 40}}}}});
  ASSERT_EQ(r->status, 202) << r->body;
  EXPECT_EQ(nlohmann::json::parse(r->body).at("warm_start").at("kept"), false);
  r = edit({{"undo", true}});
  ASSERT_EQ(r->status, 202) << r->body;
  EXPECT_EQ(nlohmann::json::parse(r->body).at("undo_of"), 1);
  ASSERT_TRUE(eventually([&] { return get_json(*server_, base).at("edits") == 3; },
                         std::chrono::seconds(30)));
  httplib::Client c = server_->client();
  ASSERT_EQ(c.Post((base + "/stop").c_str(), "", "application/json")->status, 200);
  wait_for_state(id, {"stopped", "finished", "failed"});
  EXPECT_EQ(edit({{"undo", true}})->status, 409);
  // The log: the same run (its id, its replans in one sequence of times), each edit at the
  // boundary it preceded; the edited box's next replan sees it 15 m ahead.
  const std::string log_text = c.Get((base + "/log").c_str())->body;
  const nlohmann::json log = nlohmann::json::parse(log_text);
  ASSERT_EQ(log.at("edits").size(), 3u);
  const nlohmann::json& e0 = log["edits"][0];
  const int at = e0.at("before_replan");
  ASSERT_GE(at, 3);
  ASSERT_LT(at, static_cast<int>(log["steps"].size()));
  EXPECT_DOUBLE_EQ(log["steps"][at].at("t_s").get<double>(), e0.at("t_s").get<double>());
  for (size_t i = 1; i < log["steps"].size(); ++i) {
    EXPECT_NEAR(log["steps"][i]["t_s"].get<double>() - log["steps"][i - 1]["t_s"].get<double>(),
                0.2, 1e-6)
        << "replan " << i;
  }
  EXPECT_EQ(log["edits"][2].at("undo_of"), 1);
  EXPECT_EQ(log["steps"].back()["plan"]["branches"][0]["states"].size(), 61u);
  const nlohmann::json& truth = log["steps"][at]["truth"]["agents"][0];
  EXPECT_NEAR(truth.at("s_m").get<double>(), ego_s + 15.0, 1e-3);
  // ... and replays exactly from it.
  const TempDir out("replay");
  const std::string file = (out.path() / "edited.json").string();
  std::ofstream(file) << log_text;
  const std::string cmd = std::string(DTMPC_BINARY) + " run --replay " + file + " > " +
                          (out.path() / "replay.txt").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(out.path() / "replay.txt").rdbuf();
}

TEST_F(ServerApiTest, PauseResumeStop) {
  const httplib::Result r = post_json(*server_, "/api/runs",
                                      {{"scenario", "phantom_cleared"},
                                       {"realtime_factor", 1.0},
                                       {"overrides", {{"loop.duration_s", 20.0}}}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const int id = nlohmann::json::parse(r->body).at("run_id");
  const std::string base = "/api/runs/" + std::to_string(id);
  httplib::Client c = server_->client();
  // Control requests are POSTs with a JSON content type (no body needed).
  ASSERT_EQ(c.Post((base + "/pause").c_str(), "", "application/json")->status, 200);
  nlohmann::json run = wait_for_state(id, {"paused"});
  EXPECT_EQ(run.at("state"), "paused");
  const int replans = run.at("replans");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_EQ(get_json(*server_, base).at("replans"), replans) << "a paused run does not plan";
  ASSERT_EQ(c.Post((base + "/resume").c_str(), "", "application/json")->status, 200);
  EXPECT_TRUE(eventually([&] { return get_json(*server_, base).at("replans") > replans; },
                         std::chrono::seconds(30)));
  ASSERT_EQ(c.Post((base + "/stop").c_str(), "", "application/json")->status, 200);
  run = wait_for_state(id, {"stopped", "finished", "failed"});
  EXPECT_EQ(run.at("state"), "stopped");
  EXPECT_EQ(c.Post((base + "/pause").c_str(), "", "application/json")->status, 409);
  // Stopping a run that has ended is idempotent: 200, its state unchanged.
  const auto again = c.Post((base + "/stop").c_str(), "", "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200) << again->body;
  EXPECT_EQ(nlohmann::json::parse(again->body).at("state"), "stopped");
  EXPECT_EQ(get_json(*server_, base).at("state"), "stopped");
  EXPECT_EQ(c.Post("/api/runs/999/stop", "", "application/json")->status, 404);
  const nlohmann::json log = nlohmann::json::parse(c.Get((base + "/log").c_str())->body);
  EXPECT_TRUE(log.at("stopped_early").get<bool>());
  EXPECT_EQ(log.at("steps").size(), run.at("replans").get<size_t>());
}

TEST_F(ServerApiTest, CompareStartsBothPlannersAsAGroup) {
  const nlohmann::json base = {{"scenario", "phantom_cleared"},
                               {"overrides", {{"loop.duration_s", 0.8}}}};
  httplib::Result r = post_json(*server_, "/api/compare", base);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const nlohmann::json compare = nlohmann::json::parse(r->body);
  ASSERT_EQ(compare.at("run_ids").size(), 2u);
  EXPECT_EQ(compare.at("group").get<std::string>().rfind("compare-", 0), 0u);

  std::set<std::string> planners;
  for (int id : compare.at("run_ids")) {
    const nlohmann::json run = wait_for_state(id, {"finished", "failed", "stopped"});
    EXPECT_EQ(run.at("state"), "finished");
    EXPECT_EQ(run.at("group"), compare.at("group"));
    planners.insert(run.at("planner").get<std::string>());
  }
  EXPECT_EQ(planners, (std::set<std::string>{"dt", "conventional"}));
}

TEST_F(ServerApiTest, RaceComparesEveryAvailableBackendOnTheReferenceLoopsProblems) {
  // every available backend of the registry, the first (ipopt) the reference
  std::vector<std::string> registry;
  const nlohmann::json info = get_json(*server_, "/api/info");
  for (const nlohmann::json& b : info.at("backends")) {
    if (b.at("available").get<bool>()) registry.push_back(b.at("name").get<std::string>());
  }
  ASSERT_GE(registry.size(), 2u);
  // riccati_ipm needs no external library: it is available on every build and races too
  EXPECT_NE(std::find(registry.begin(), registry.end(), "riccati_ipm"), registry.end());
  const nlohmann::json body = {
      {"scenario", "phantom_cleared"},
      {"budget_mode", "iterations"},
      {"time_budget_s", {{registry.back(), 0.3}}},
      {"overrides", {{"loop.duration_s", 0.8}, {"horizon.num_steps", 24}}}};
  httplib::Result r = post_json(*server_, "/api/race", body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const nlohmann::json started = nlohmann::json::parse(r->body);
  ASSERT_EQ(started.at("run_ids").size(), 1u);
  EXPECT_EQ(started.at("backends"), registry);
  EXPECT_EQ(started.at("reference"), registry.front());
  const int id = started.at("run_id");
  const nlohmann::json run = wait_for_state(id, {"finished", "failed", "stopped"});
  EXPECT_EQ(run.at("state"), "finished") << run;
  EXPECT_EQ(run.at("kind"), "race");
  EXPECT_EQ(run.at("backend"), registry.front());
  EXPECT_EQ(run.at("race_backends"), registry);

  httplib::Client c = server_->client();
  const nlohmann::json log =
      nlohmann::json::parse(c.Get(("/api/runs/" + std::to_string(id) + "/log").c_str())->body);
  const httplib::Result rr = c.Get(("/api/runs/" + std::to_string(id) + "/race").c_str());
  ASSERT_TRUE(rr);
  ASSERT_EQ(rr->status, 200) << rr->body;
  const nlohmann::json race = nlohmann::json::parse(rr->body);
  EXPECT_EQ(race.at("reference"), registry.front());
  EXPECT_EQ(race.at("backends"), registry);
  ASSERT_EQ(race.at("replans").size(), log.at("steps").size());
  ASSERT_GE(race.at("replans").size(), 2u);
  for (size_t i = 0; i < race.at("replans").size(); ++i) {
    const nlohmann::json& rep = race.at("replans")[i];
    const nlohmann::json& step = log.at("steps")[i];
    EXPECT_EQ(rep.at("index"), i);
    EXPECT_EQ(rep.at("t_s"), step.at("t_s"));
    ASSERT_EQ(rep.at("entries").size(), registry.size());
    for (size_t b = 0; b < registry.size(); ++b) {
      const nlohmann::json& e = rep.at("entries")[b];
      EXPECT_EQ(e.at("backend"), registry[b]);
      for (const char* key : {"status", "accepted", "solve_ms", "iterations", "met_realtime_budget",
                              "plan_distance_m", "max_violation_by_family", "verdict"}) {
        EXPECT_TRUE(e.contains(key)) << key;
      }
      const nlohmann::json& v = e.at("verdict");
      EXPECT_EQ(v.at("cost_by_family").size(),
                5u);  // drive, comfort, collision, mpcc, regularization
      EXPECT_TRUE(v.contains("max_violation") && v.contains("label") && v.contains("ok"));
      // every solve ran (no fault in this scenario): each plan has its distance
      ASSERT_TRUE(e.at("plan_distance_m").is_number()) << e;
      EXPECT_GE(e.at("plan_distance_m").get<double>(), 0.0);
      if (b == 0) {
        EXPECT_EQ(e.at("plan_distance_m").get<double>(), 0.0);
      }
      EXPECT_TRUE(v.at("total_cost").is_number()) << e;
      EXPECT_TRUE(v.at("max_violation").is_number()) << e;
      if (e.at("met_realtime_budget").get<bool>()) {
        EXPECT_TRUE(e.at("accepted").get<bool>());
      }
    }
    // the reference's entry is the logged replan itself
    EXPECT_EQ(rep.at("entries")[0].at("verdict"), step.at("verdict"));
    EXPECT_EQ(rep.at("entries")[0].at("iterations"), step.at("solver").at("iterations"));
  }
  // the budget given to the last backend, in iterations: 0.3 s at that backend's own rate
  const double rate = log.at("config").at(registry.back()).at("iterations_per_s").get<double>();
  EXPECT_EQ(race.at("replans").back().at("entries").back().at("iteration_budget"),
            static_cast<int>(std::floor(0.3 * rate)));
  ASSERT_EQ(race.at("standings").size(), registry.size());
  for (size_t b = 0; b < registry.size(); ++b) {
    const nlohmann::json& s = race.at("standings")[b];
    EXPECT_EQ(s.at("backend"), registry[b]);
    EXPECT_EQ(s.at("replans"), race.at("replans").size());
    EXPECT_LE(s.at("met_budget").get<int>(), s.at("accepted").get<int>());
    EXPECT_EQ(s.at("cost_by_family_mean").size(), 5u);
    for (const char* key :
         {"solve_ms_median", "total_cost_mean", "max_violation", "plan_distance_median_m",
          "plan_distance_max_m", "common_replans", "reference_total_cost_mean"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
  }
  // one `race` event per replan on the stream, with the standings so far
  const std::vector<SseEvent> events = read_events(
      *server_,
      [&](const std::vector<SseEvent>& ev) {
        size_t n = 0;
        for (const SseEvent& e : ev) {
          if (e.type == "race" && nlohmann::json::parse(e.data).at("run_id") == id) ++n;
        }
        return n >= race.at("replans").size();
      },
      std::chrono::seconds(30), 0);
  std::vector<nlohmann::json> race_events;
  for (const SseEvent& e : events) {
    if (e.type != "race") continue;
    const nlohmann::json d = nlohmann::json::parse(e.data);
    if (d.at("run_id") == id) race_events.push_back(d);
  }
  ASSERT_EQ(race_events.size(), race.at("replans").size());
  EXPECT_EQ(race_events.back().at("standings"), race.at("standings"));
  EXPECT_EQ(race_events.back().at("entries"), race.at("replans").back().at("entries"));

  // a run that is not a race has no race table
  const nlohmann::json runs = get_json(*server_, "/api/runs");
  for (const nlohmann::json& other : runs) {
    if (other.at("kind") == "race") continue;
    EXPECT_EQ(
        c.Get(("/api/runs/" + std::to_string(other.at("run_id").get<int>()) + "/race").c_str())
            ->status,
        404);
    break;
  }
  EXPECT_EQ(c.Get("/api/runs/99999/race")->status, 404);
}

TEST_F(ServerApiTest, RaceRefusesWhatItCannotRace) {
  const nlohmann::json base = {{"scenario", "phantom_cleared"}};
  auto refused = [&](nlohmann::json extra, const std::string& pointer) {
    nlohmann::json body = base;
    for (auto& [k, v] : extra.items()) body[k] = v;
    const httplib::Result r = post_json(*server_, "/api/race", body);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << body << " -> " << r->body;
    const nlohmann::json err = nlohmann::json::parse(r->body);
    EXPECT_EQ(err.at("errors")[0].at("pointer"), pointer) << r->body;
  };
  refused({{"backends", {"ipopt", "ipopt"}}}, "/backends/1");
  refused({{"backends", {"ipopt"}}}, "/backends");
  refused({{"backends", {"ipopt", "no_such_backend"}}}, "/backends/1");
  refused({{"backends", {"ipopt", "ceres"}}, {"time_budget_s", {{"slsqp", 1.0}}}},
          "/time_budget_s/slsqp");
  refused({{"time_budget_s", {{"ceres", -1.0}}}}, "/time_budget_s/ceres");
  refused({{"budget_mode", "sometimes"}}, "/budget_mode");
}

}  // namespace
}  // namespace dtmpc::testing
