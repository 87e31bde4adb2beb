// Requests found by the libFuzzer target tests/fuzz/fuzz_server_requests.cc that the server did
// not answer with a clear 4xx; each now gets a JSON error naming the reason.

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

// A body that is not JSON and holds bytes that are not UTF-8: the syntax error's message quotes
// the token, and writing that message as JSON threw inside the error handler, so the client got
// a bare 500 "internal server error". Now: 400 with the syntax error, the bad bytes as U+FFFD.
TEST(FuzzFindings, SyntaxErrorQuotingBytesThatAreNotUtf8IsA400) {
  const TempDir user("fuzz_findings");
  const ServerProcess server({"--no-autostart", "--scenario-dir", user.str()});
  httplib::Client c = server.client();
  for (const char* path :
       {"/api/validate", "/api/runs", "/api/compare", "/api/race", "/api/scenarios/fuzz_saved"}) {
    const std::string body = "{\"backend\"\xe1\xff\xfe:\"slsqp\"duratio,\"scenario\":\"x\"}";
    const httplib::Result r = c.Post(path, body, "application/json");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 400) << path << ": " << r->body;
    const nlohmann::json j = nlohmann::json::parse(r->body);  // valid UTF-8 JSON
    const std::string error = j.at("error").get<std::string>();
    EXPECT_NE(error.find("request body"), std::string::npos) << error;
    EXPECT_NE(error.find("\xEF\xBF\xBD"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace dtmpc::testing
