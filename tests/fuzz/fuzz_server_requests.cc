// libFuzzer target: the dashboard server's request-body decoders (src/server: POST /api/validate,
// POST /api/scenarios/{name} (save), POST /api/runs, /api/compare and /api/race (start)), through
// the real server: a DashboardServer on 127.0.0.1 (ephemeral port) in this process, reached by
// cpp-httplib's client over one keep-alive connection.
//
// Input: byte 0 picks the route (modulo 5), the rest is the request body. The server runs with
// max_active_runs 0, so a request that passes every check is decoded in full and then refused
// with 429 instead of starting a closed-loop run; saves go to a temporary user scenario directory.
// A clear rejection is a 4xx whose JSON body has a non-empty "error" and, when it lists
// "errors", a "pointer" and a non-empty "message" in each. The target aborts on a crash, a
// sanitizer finding, a 5xx (an exception the routes did not map to a reason), a missing response
// or an unclear rejection. Seeds: tests/fuzz/make_seeds.cc.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

// glibc's <resolv.h>, included by httplib.h, defines `_res` as a macro; Eigen (through the dtmpc
// headers below) uses `_res` as a parameter name (as in src/server/api.h).
#undef _res

#include "dtmpc/server/dashboard_server.h"

namespace {

namespace fs = std::filesystem;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_server_requests: %s\n", what.c_str());
  std::abort();
}

struct Harness {
  std::string user_dir;
  dtmpc::server::DashboardServer* server = nullptr;
  httplib::Client* client = nullptr;

  Harness() {
    std::string pattern = (fs::temp_directory_path() / "dtmpc-fuzz-server-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) finding("mkdtemp failed");
    user_dir = pattern;
    dtmpc::server::ServerOptions o;
    o.port = 0;
    o.autostart = false;
    o.builtin_scenario_dir = DTMPC_SOURCE_DIR "/scenarios";
    o.user_scenario_dir = user_dir;
    o.web_dir = user_dir;  // no page: the API only
    o.runs.max_active_runs = 0;
    server = new dtmpc::server::DashboardServer(o);
    const int port = server->bind();
    std::thread([s = server] { s->run(); }).detach();
    client = new httplib::Client("127.0.0.1", port);
    client->set_keep_alive(true);
    client->set_tcp_nodelay(true);  // no 40 ms delayed-ACK stall between header and body
    client->set_read_timeout(60, 0);
  }
};

Harness& harness() {
  static Harness* h = new Harness;  // lives until exit: the server thread uses it
  return *h;
}

void check_rejection(int status, const std::string& body, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception&) {
    finding(path + ": " + std::to_string(status) + " with a body that is not JSON: " + body);
  }
  if (!j.is_object() || !j.contains("error") || !j["error"].is_string() ||
      j["error"].get<std::string>().empty()) {
    finding(path + ": " + std::to_string(status) + " without an \"error\" message: " + body);
  }
  if (!j.contains("errors")) return;
  if (!j["errors"].is_array()) finding(path + ": \"errors\" is not an array: " + body);
  for (const nlohmann::json& e : j["errors"]) {
    if (!e.is_object() || !e.contains("pointer") || !e["pointer"].is_string() ||
        !e.contains("message") || !e["message"].is_string() ||
        e["message"].get<std::string>().empty()) {
      finding(path + ": an \"errors\" item without pointer and message: " + body);
    }
    const std::string pointer = e["pointer"].get<std::string>();
    if (!pointer.empty() && pointer.front() != '/') {
      finding(path + ": an error pointer that is not a JSON pointer: " + body);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kPaths[] = {"/api/validate", "/api/scenarios/fuzz_saved", "/api/runs",
                                       "/api/compare", "/api/race"};
  const std::string path = kPaths[data[0] % 5];
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  Harness& h = harness();
  const httplib::Result res = h.client->Post(path, body, "application/json");
  if (!res) finding(path + ": no response (" + httplib::to_string(res.error()) + ")");
  const int status = res->status;
  if (status == 200 || status == 201) return 0;
  if (status >= 400 && status < 500) {
    check_rejection(status, res->body, path);
    return 0;
  }
  finding(path + ": status " + std::to_string(status) + ": " + res->body);
}
