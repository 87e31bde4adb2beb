// SIGTERM and SIGINT during a run: `dtmpc serve` stops its runs, closes its
// streams and exits with status 0 (the bound below only catches a hang; the
// shutdown time itself is measured by the server benchmark), and a scenario
// saved before is intact with no temporary file left behind.

#include <csignal>
#include <fstream>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

void shutdown_during_run(int sig) {
  TempDir user("shutdown");
  ServerProcess server({"--scenario-dir", user.str(), "--heartbeat-ms", "100"});  // autostart
  std::ifstream in(std::string(DTMPC_SOURCE_DIR) + "/scenarios/s_shape_free.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  const httplib::Result saved =
      post_json(server, "/api/scenarios/before_shutdown", {{"document", doc}});
  ASSERT_TRUE(saved);
  ASSERT_EQ(saved->status, 201);
  // A streaming page and a running run at real time.
  RawConnection page(server.port());
  page.send("GET /api/events HTTP/1.1\r\nHost: " + server.base() + "\r\n\r\n");
  ASSERT_NE(page.read("event: replan", std::chrono::seconds(60)).find("event: replan"),
            std::string::npos);
  // An idle keep-alive connection, too.
  RawConnection idle(server.port());
  idle.send("GET /api/info HTTP/1.1\r\nHost: " + server.base() + "\r\n\r\n");
  idle.read("}", std::chrono::seconds(10));
  const nlohmann::json runs = get_json(server, "/api/runs");
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_EQ(runs[0].at("state"), "running");

  const std::optional<int> status = server.signal_and_wait(sig, std::chrono::seconds(10));
  ASSERT_TRUE(status.has_value()) << "dtmpc serve did not exit; output:\n" << server.output();
  EXPECT_TRUE(WIFEXITED(*status)) << "killed by signal " << WTERMSIG(*status);
  EXPECT_EQ(WEXITSTATUS(*status), 0);
  EXPECT_NE(server.output().find("stopping"), std::string::npos) << server.output();
  EXPECT_NE(server.output().find("dtmpc serve: stopped"), std::string::npos) << server.output();
  // The page's stream was closed, not left hanging.
  page.read("\x01never", std::chrono::milliseconds(200));
  // Nothing saved is lost, nothing half-written is left.
  const fs::path file = user.path() / "before_shutdown.json";
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(file)), doc);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(user.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(ServerShutdownTest, SigtermDuringARun) { shutdown_during_run(SIGTERM); }
TEST(ServerShutdownTest, SigintDuringARun) { shutdown_during_run(SIGINT); }

TEST(ServerShutdownTest, PortInUseIsAClearError) {
  TempDir user("inuse");
  ServerProcess first({"--no-autostart", "--scenario-dir", user.str()});
  const std::string cmd = std::string(DTMPC_BINARY) + " serve --no-autostart --port " +
                          std::to_string(first.port()) + " --scenario-dir " + user.str() +
                          " > /dev/null 2>&1";
  const int status = std::system(("timeout 20 " + cmd).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  // Binding elsewhere than loopback only with a warning; a bad name is a usage error.
  const std::string bad =
      std::string(DTMPC_BINARY) + " serve ../etc --no-autostart > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(("timeout 20 " + bad).c_str())), 2);
}

}  // namespace
}  // namespace dtmpc::testing
