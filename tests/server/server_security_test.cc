// The request filter and the static files of `dtmpc serve`, against the real
// server: path traversal, oversized bodies, wrong content types, foreign Host
// and Origin headers. Each refusal is checked for its status and message, and
// afterwards the server still serves and a scenario saved before is intact.

#include <fstream>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

class ServerSecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new TempDir("security");
    fs::create_directories(root_->path() / "web" / "assets");
    fs::create_directories(root_->path() / "user");
    std::ofstream(root_->path() / "web" / "index.html") << "<!doctype html><title>dash</title>";
    std::ofstream(root_->path() / "web" / "assets" / "app.js") << "console.log('dtmpc');";
    std::ofstream(root_->path() / "secret.txt") << "top secret";
    std::ofstream(root_->path() / "web" / ".env") << "hidden";
    fs::create_symlink(root_->path() / "secret.txt", root_->path() / "web" / "link.txt");
    server_ =
        new ServerProcess({"--no-autostart", "--scenario-dir", (root_->path() / "user").string(),
                           "--web-dir", (root_->path() / "web").string()});
    // A scenario saved before the hostile requests: it must survive them.
    std::ifstream in(std::string(DTMPC_SOURCE_DIR) + "/scenarios/phantom_cleared.json");
    saved_document_ = new nlohmann::json(nlohmann::json::parse(in));
    const httplib::Result r =
        post_json(*server_, "/api/scenarios/kept", {{"document", *saved_document_}});
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
  }
  static void TearDownTestSuite() {
    delete server_;
    delete saved_document_;
    delete root_;
  }
  void TearDown() override {
    // The server still serves, and the saved scenario is unchanged.
    const nlohmann::json info = get_json(*server_, "/api/info");
    EXPECT_EQ(info.at("schema"), "dtmpc.run/2");
    const nlohmann::json kept = get_json(*server_, "/api/scenarios/kept");
    EXPECT_EQ(kept.at("document"), *saved_document_);
    EXPECT_EQ(kept.at("source"), "user");
  }

  static std::string get(const std::string& target, const std::string& extra_headers = "") {
    return raw_request(server_->port(), "GET " + target + " HTTP/1.1\r\nHost: " + server_->base() +
                                            "\r\n" + extra_headers + "Connection: close\r\n\r\n");
  }

  static TempDir* root_;
  static ServerProcess* server_;
  static nlohmann::json* saved_document_;
};
TempDir* ServerSecurityTest::root_ = nullptr;
ServerProcess* ServerSecurityTest::server_ = nullptr;
nlohmann::json* ServerSecurityTest::saved_document_ = nullptr;

TEST_F(ServerSecurityTest, ServesThePageAndItsAssets) {
  const std::string index = get("/");
  EXPECT_EQ(status_of(index), 200);
  EXPECT_NE(index.find("<title>dash</title>"), std::string::npos);
  EXPECT_NE(index.find("Content-Type: text/html"), std::string::npos);
  EXPECT_NE(index.find("Content-Security-Policy: default-src 'self'"), std::string::npos);
  const std::string js = get("/assets/app.js");
  EXPECT_EQ(status_of(js), 200);
  EXPECT_NE(js.find("Content-Type: text/javascript"), std::string::npos);
}

TEST_F(ServerSecurityTest, PathTraversalIsRefused) {
  for (const std::string target :
       std::vector<const char*>{"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt",
                                "/assets/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt",
                                "/assets/..%2f..%2fsecret.txt", "/%2e%2e%5csecret.txt", "/link.txt",
                                "/.env", "//etc/passwd", "/assets/", "/assets", "/%00index.html"}) {
    const std::string response = get(target);
    EXPECT_EQ(status_of(response), 404) << target << "\n" << response.substr(0, 200);
    EXPECT_EQ(response.find("top secret"), std::string::npos) << target;
    EXPECT_EQ(response.find("hidden"), std::string::npos) << target;
  }
}

TEST_F(ServerSecurityTest, OversizedBodyGets413) {
  const std::string body = "{\"a\":\"" + std::string(2u << 20, 'x') + "\"}";
  httplib::Client c = server_->client();
  const httplib::Result r = c.Post("/api/validate", body, "application/json");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 413);
  EXPECT_NE(r->body.find("larger than 1048576 bytes"), std::string::npos) << r->body;
  // Also for a save: nothing is written.
  const httplib::Result s = c.Post("/api/scenarios/kept", body, "application/json");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, 413);
}

TEST_F(ServerSecurityTest, WrongContentTypeGets415) {
  httplib::Client c = server_->client();
  for (const char* type :
       {"text/plain", "application/x-www-form-urlencoded", "multipart/form-data"}) {
    const httplib::Result r =
        c.Post("/api/scenarios/kept", R"({"document": {}, "overwrite": true})", type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 415) << type;
    EXPECT_NE(r->body.find("Content-Type must be application/json"), std::string::npos);
  }
  const std::string none =
      raw_request(server_->port(), "POST /api/runs HTTP/1.1\r\nHost: " + server_->base() +
                                       "\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}");
  EXPECT_EQ(status_of(none), 415);
  // application/json with a charset is fine (the body is then judged: 422).
  const httplib::Result ok =
      c.Post("/api/validate", R"({"name": "x"})", "application/json; charset=utf-8");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 422);
}

TEST_F(ServerSecurityTest, ForeignHostIsRefused) {
  const std::string port = std::to_string(server_->port());
  for (const std::string& host :
       std::vector<std::string>{"evil.example:" + port, "evil.example", "127.0.0.1:1",
                                "localhost.evil.example:" + port, "10.0.0.1:" + port}) {
    const std::string r = raw_request(server_->port(), "GET /api/info HTTP/1.1\r\nHost: " + host +
                                                           "\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(status_of(r), 403) << host;
    EXPECT_NE(r.find("DNS rebinding"), std::string::npos) << host;
  }
  for (const std::string& host :
       std::vector<std::string>{"localhost:" + port, "127.0.0.1:" + port, "[::1]:" + port}) {
    const std::string r = raw_request(server_->port(), "GET /api/info HTTP/1.1\r\nHost: " + host +
                                                           "\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(status_of(r), 200) << host;
  }
  const std::string missing =
      raw_request(server_->port(), "GET /api/info HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(missing), 400);
}

TEST_F(ServerSecurityTest, ForeignOriginIsRefused) {
  httplib::Client c = server_->client();
  const httplib::Headers evil = {{"Origin", "http://evil.example"}};
  const httplib::Result post = c.Post("/api/scenarios/kept", evil,
                                      R"({"document": {}, "overwrite": true})", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 403);
  EXPECT_NE(post->body.find("cross-origin"), std::string::npos);
  const httplib::Result get = c.Get("/api/scenarios", evil);
  ASSERT_TRUE(get);
  EXPECT_EQ(get->status, 403);
  const httplib::Result events = c.Get("/api/events", {{"Origin", "null"}});
  ASSERT_TRUE(events);
  EXPECT_EQ(events->status, 403);
  const httplib::Result cross = c.Get("/api/scenarios", {{"Sec-Fetch-Site", "cross-site"}});
  ASSERT_TRUE(cross);
  EXPECT_EQ(cross->status, 403);
  // The page's own origin passes.
  const httplib::Result same = c.Post("/api/validate", {{"Origin", "http://" + server_->base()}},
                                      R"({"name": "x"})", "application/json");
  ASSERT_TRUE(same);
  EXPECT_EQ(same->status, 422);
  // No CORS: preflights and other methods are refused.
  const std::string options = raw_request(
      server_->port(), "OPTIONS /api/runs HTTP/1.1\r\nHost: " + server_->base() +
                           "\r\nOrigin: http://evil.example\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of(options), 405);
  EXPECT_EQ(options.find("Access-Control-Allow-Origin"), std::string::npos);
}

TEST_F(ServerSecurityTest, MalformedJsonAndUnknownEndpoints) {
  httplib::Client c = server_->client();
  const httplib::Result bad = c.Post("/api/validate", "{\"a\": 1, \"a\": 2}", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("duplicate"), std::string::npos) << bad->body;
  const httplib::Result unknown = c.Get("/api/nothing");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(nlohmann::json::parse(unknown->body).at("error"), "no API endpoint GET /api/nothing");
}

TEST(ServerMissingPageTest, RootSaysHowToBuildThePage) {
  TempDir dir("nopage");
  ServerProcess server({"--no-autostart", "--scenario-dir", dir.str(), "--web-dir",
                        (dir.path() / "no-dist").string()});
  httplib::Client c = server.client();
  const httplib::Result r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_NE(r->body.find("npm ci"), std::string::npos) << r->body;
  EXPECT_NE(r->body.find("bash scripts/run.sh"), std::string::npos);
  // The API works without the page.
  const httplib::Result s = c.Get("/api/scenarios");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, 200);
  EXPECT_NE(s->body.find("phantom_cleared"), std::string::npos);
}

}  // namespace
}  // namespace dtmpc::testing
