// Benchmarks of the dashboard server's targets (docs/dashboard.md,
// "Server targets"). Not a test: it measures and reports, it asserts nothing.
//
//   build/ci/tests/server/server_bench [--trials N] [--json FILE] [--only PART]
//
// Each part starts the real `dtmpc serve` on 127.0.0.1 port 0:
//   1. event size: every `replan` frame on the wire of M = 2 replans
//      (N = 60) over several scenarios: median, p95, max bytes;
//   2. replan -> SSE latency, server side: record made -> frame written to
//      the socket, from the server's own statistics (GET /api/stats), with 1
//      and with 8 connected streams;
//   3. planner slowdown: the median replan (setup + solve, from the run log)
//      of a real-time run with 0 and with 8 connected streams, alternating
//      trials;
//   4. edit -> first new plan: POST /api/runs with an edited document (the
//      phantom 5 m closer) until the first replan event of the new run is
//      read, minus that replan's own setup + solve time;
//   5. shutdown: SIGTERM during a run with streams open -> process exit;
//   6. serialization (in this process, no server): CPU and wall time of
//      step_to_json + dump of phantom_cleared's first (M = 2) record;
//   7. slow clients: 100 connections that each trickle a header line every
//      2 s (a slow-loris; one the server closes is opened again, so 100 are
//      open throughout), for 20 s, while GET /api/info is timed every
//      500 ms (10 s timeout) and an event stream connected before them
//      counts its heartbeats (gaps between them).
// DTMPC_SERVE_BINARY=PATH runs the parts against another build of dtmpc
// (e.g. one without a fix, for a before/after comparison).

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <thread>

#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "server_test_util.h"

namespace dtmpc::testing {
namespace {

struct Stats {
  double median = 0, p95 = 0, max = 0;
  std::size_t n = 0;
};

Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)]; };
  s.median = at(0.5);
  s.p95 = at(0.95);
  s.max = v.back();
  return s;
}

nlohmann::json to_json(const Stats& s) {
  return {{"median", s.median}, {"p95", s.p95}, {"max", s.max}, {"n", s.n}};
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

nlohmann::json scenario_file(const std::string& name) {
  std::ifstream in(std::string(DTMPC_SOURCE_DIR) + "/scenarios/" + name + ".json");
  return nlohmann::json::parse(in);
}

int start_run(const ServerProcess& server, const nlohmann::json& body) {
  const httplib::Result r = post_json(server, "/api/runs", body);
  if (!r || r->status != 201) {
    throw std::runtime_error("POST /api/runs failed: " +
                             (r ? r->body : httplib::to_string(r.error())));
  }
  return nlohmann::json::parse(r->body).at("run_id");
}

nlohmann::json wait_ended(const ServerProcess& server, int id) {
  nlohmann::json run;
  eventually(
      [&] {
        run = get_json(server, "/api/runs/" + std::to_string(id));
        const std::string s = run.at("state");
        return s != "running" && s != "paused";
      },
      std::chrono::minutes(10));
  return run;
}

nlohmann::json run_log(const ServerProcess& server, int id) {
  httplib::Client c = server.client(120);
  return nlohmann::json::parse(c.Get(("/api/runs/" + std::to_string(id) + "/log").c_str())->body);
}

/// `count` streams reading /api/events until stop() (each on its own thread).
class Streams {
 public:
  Streams(const ServerProcess& server, int count) {
    for (int i = 0; i < count; ++i) {
      threads_.emplace_back([this, &server] {
        httplib::Client c = server.client(600);
        c.Get("/api/events", [this](const char*, size_t len) {
          bytes_ += len;
          return !stop_;
        });
      });
    }
    eventually([&] { return get_json(server, "/api/stats").at("sse_clients") >= count; },
               std::chrono::seconds(20));
  }
  ~Streams() { stop(); }
  void stop() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
    threads_.clear();
  }
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> bytes_{0};
  std::vector<std::thread> threads_;
};

nlohmann::json bench_event_size(const TempDir& user) {
  ServerProcess server({"--no-autostart", "--scenario-dir", user.str(), "--realtime-factor", "0"});
  std::vector<double> two_branch, all;
  nlohmann::json per_scenario = nlohmann::json::object();
  for (const char* name : {"phantom_cleared", "phantom_persistent", "s_shape_two_groups",
                           "corner_180_two_groups", "limited_fov_intersection"}) {
    const std::uint64_t after = get_json(server, "/api/stats").at("last_event_id");
    const int id =
        start_run(server, {{"scenario", name}, {"overrides", {{"loop.duration_s", 4.0}}}});
    const std::vector<SseEvent> events = read_events(
        server,
        [&](const std::vector<SseEvent>& ev) {
          return std::any_of(ev.begin(), ev.end(), [&](const SseEvent& e) {
            return e.type == "run_state" &&
                   e.data.find("\"state\":\"running\"") == std::string::npos &&
                   e.data.find("\"run_id\":" + std::to_string(id) + ",") != std::string::npos;
          });
        },
        std::chrono::minutes(10), after);
    std::vector<double> sizes;
    for (const SseEvent& e : events) {
      if (e.type != "replan") continue;
      // On the wire: "id: N\nevent: replan\ndata: " + data + "\n\n".
      const double bytes = static_cast<double>(
          e.data.size() + e.id.size() + std::string("id: \nevent: replan\ndata: \n\n").size());
      const nlohmann::json r = nlohmann::json::parse(e.data);
      all.push_back(bytes);
      if (r.at("plan").at("branches").size() == 2 &&
          r.at("plan").at("branches")[0].at("states").size() == 61) {
        two_branch.push_back(bytes);
        sizes.push_back(bytes);
      }
    }
    per_scenario[name] = to_json(stats_of(sizes));
  }
  return {{"two_branch_n60_bytes", to_json(stats_of(two_branch))},
          {"all_replans_bytes", to_json(stats_of(all))},
          {"two_branch_by_scenario", per_scenario}};
}

/// CPU time [ms] the process `pid` has used (user + system, all threads).
double cpu_ms(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return 1000.0 * (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

/// Median replan (setup + solve) [ms] of a real-time phantom_persistent run
/// (two branches throughout; a 2 s budget so that no solve is cut at the
/// default 0.2 s on a loaded machine), the server's latency statistics, and
/// the server process's CPU time per replan.
std::pair<double, nlohmann::json> timed_run(const ServerProcess& server, int streams) {
  Streams s(server, streams);
  const double cpu0 = cpu_ms(server.pid());
  const int id =
      start_run(server, {{"scenario", "phantom_persistent"},
                         {"realtime_factor", 1.0},
                         {"overrides", {{"loop.duration_s", 6.0}, {"solver.time_budget_s", 2.0}}}});
  const nlohmann::json ended = wait_ended(server, id);
  std::fprintf(stderr, "    run %d %s, %d replans\n", id,
               ended.at("state").get<std::string>().c_str(), ended.at("replans").get<int>());
  const double cpu = cpu_ms(server.pid()) - cpu0;
  const double planner_cpu = ended.at("cpu_ms").get<double>() / ended.at("replans").get<double>();
  const nlohmann::json stats = get_json(server, "/api/stats");
  s.stop();
  std::vector<double> replan_ms;
  const nlohmann::json log = run_log(server, id);  // (a range-for over run_log(...).at() dangles)
  for (const nlohmann::json& step : log.at("steps")) {
    replan_ms.push_back(step.at("solver").at("setup_ms").get<double>() +
                        step.at("solver").at("solve_ms").get<double>());
  }
  nlohmann::json latency = stats.at("latency_us");
  latency["queued"] = stats.at("queued_latency_us");
  latency["server_cpu_ms_per_replan"] = cpu / std::max<std::size_t>(1, replan_ms.size());
  latency["planner_cpu_ms_per_replan"] = planner_cpu;
  return {stats_of(replan_ms).median, latency};
}

nlohmann::json bench_clients(const TempDir& user, int trials) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<double> none, eight, cpu_none, cpu_eight, planner_none, planner_eight;
  nlohmann::json latency1, latency8;
  for (int t = 0; t < trials; ++t) {
    for (int streams : {0, 8, 1}) {
      // A fresh server per trial: the latency statistics are per process.
      ServerProcess server({"--no-autostart", "--scenario-dir", user.str()});
      const auto [median, latency] = timed_run(server, streams);
      const double cpu = latency.at("server_cpu_ms_per_replan");
      const double planner = latency.at("planner_cpu_ms_per_replan");
      if (streams == 0) {
        none.push_back(median);
        cpu_none.push_back(cpu);
        planner_none.push_back(planner);
      }
      if (streams == 8) {
        eight.push_back(median);
        cpu_eight.push_back(cpu);
        planner_eight.push_back(planner);
        latency8.push_back(latency);
      }
      if (streams == 1) latency1.push_back(latency);
      std::fprintf(stderr,
                   "  trial %d, %d streams: median replan %.2f ms (wall), planner thread CPU %.2f "
                   "ms/replan, server CPU %.2f ms/replan, latency p95 %.0f us\n",
                   t, streams, median, planner, cpu, latency.at("p95").get<double>());
    }
  }
  const Stats a = stats_of(none), b = stats_of(eight);
  out["median_replan_ms_no_stream"] = none;
  out["median_replan_ms_8_streams"] = eight;
  out["slowdown_percent"] = 100.0 * (b.median / a.median - 1.0);
  out["server_cpu_ms_per_replan_no_stream"] = cpu_none;
  out["server_cpu_ms_per_replan_8_streams"] = cpu_eight;
  out["planner_cpu_ms_per_replan_no_stream"] = planner_none;
  out["planner_cpu_ms_per_replan_8_streams"] = planner_eight;
  out["planner_cpu_slowdown_percent"] =
      100.0 * (stats_of(planner_eight).median / stats_of(planner_none).median - 1.0);
  out["latency_us_1_stream"] = latency1;
  out["latency_us_8_streams"] = latency8;
  return out;
}

nlohmann::json bench_edit(const TempDir& user, int trials) {
  ServerProcess server({"--no-autostart", "--scenario-dir", user.str(), "--realtime-factor", "0"});
  nlohmann::json doc = scenario_file("phantom_cleared");
  doc["agents"][0]["s_m"] = doc["agents"][0]["s_m"].get<double>() - 5.0;  // 5 m closer
  doc["duration_s"] = 0.8;
  std::vector<double> total, overhead, replan;
  for (int t = 0; t < trials; ++t) {
    const std::uint64_t after = get_json(server, "/api/stats").at("last_event_id");
    std::atomic<bool> listening{false};
    Clock::time_point sent;
    double received_ms = -1.0;
    nlohmann::json first;
    std::thread reader([&] {
      httplib::Client c = server.client(120);
      SseParser parser;
      c.Get("/api/events", {{"Last-Event-ID", std::to_string(after)}},
            [&](const char* data, size_t len) {
              listening = true;
              parser.feed(data, len);
              for (const SseEvent& e : parser.events()) {
                if (e.type != "replan") continue;
                received_ms = ms_since(sent);
                first = nlohmann::json::parse(e.data);
                return false;
              }
              return true;
            });
    });
    eventually([&] { return listening.load(); }, std::chrono::seconds(10));
    sent = Clock::now();
    const int id = start_run(server, {{"document", doc}});
    reader.join();
    const double own = first.at("solver").at("setup_ms").get<double>() +
                       first.at("solver").at("solve_ms").get<double>();
    total.push_back(received_ms);
    replan.push_back(own);
    overhead.push_back(received_ms - own);
    wait_ended(server, id);
  }
  return {{"post_to_first_replan_ms", to_json(stats_of(total))},
          {"first_replan_ms", to_json(stats_of(replan))},
          {"overhead_ms", to_json(stats_of(overhead))}};
}

nlohmann::json bench_shutdown(const TempDir& user, int trials) {
  std::vector<double> ms;
  for (int t = 0; t < trials; ++t) {
    ServerProcess server({"--scenario-dir", user.str()});  // autostart, real time
    Streams s(server, 4);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    const Clock::time_point t0 = Clock::now();
    const std::optional<int> status = server.signal_and_wait(SIGTERM, std::chrono::seconds(10));
    ms.push_back(status ? ms_since(t0) : 1e9);
    s.stop();
  }
  return {{"sigterm_to_exit_ms", to_json(stats_of(ms))}};
}

nlohmann::json bench_serialize(int trials) {
  const Scenario scenario =
      load_scenario("phantom_cleared", {"loop.duration_s=0.4", "solver.time_budget_s=2.0"});
  const RunResult run = run_closed_loop(scenario);
  std::vector<double> cpu, wall;
  std::size_t bytes = 0;
  constexpr int kRepetitions = 200;
  for (int t = 0; t < trials; ++t) {
    const Clock::time_point w0 = Clock::now();
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < kRepetitions; ++i) bytes = step_to_json(run, 0).dump().size();
    cpu.push_back(1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / kRepetitions);
    wall.push_back(ms_since(w0) / kRepetitions);
  }
  return {{"record_bytes", bytes},
          {"branches", run.steps.at(0).plan.num_branches()},
          {"cpu_ms", to_json(stats_of(cpu))},
          {"wall_ms", to_json(stats_of(wall))}};
}

/// Part 7 (see the header).
nlohmann::json bench_slow_clients(const TempDir& user, int seconds_held) {
  ServerProcess server({"--no-autostart", "--scenario-dir", user.str()});
  const std::string host = "Host: " + server.base() + "\r\n";
  RawConnection sse(server.port());
  sse.send("GET /api/events HTTP/1.1\r\n" + host + "\r\n");
  sse.read("event: hello", std::chrono::seconds(20));
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 100; ++i) {
    slow.push_back(std::make_unique<RawConnection>(server.port()));
    slow.back()->send("GET /api/info HTTP/1.1\r\n");
  }
  std::atomic<bool> running{true};
  int reopened = 0;  // the attacker keeps 100 open: one the server cut off is opened again
  std::thread trickle([&] {
    for (int round = 0; running; ++round) {
      for (auto& c : slow) {
        if (c->readable_now()) {  // answered (408) or closed by the server
          c = std::make_unique<RawConnection>(server.port());
          c->send("GET /api/info HTTP/1.1\r\n");
          ++reopened;
        }
        c->send("X-Slow-" + std::to_string(round) + ": 1\r\n");
      }
      for (int t = 0; t < 100 && running; ++t)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  // heartbeats of the existing stream, timestamped as they arrive
  std::vector<double> beats;
  std::thread reader([&] {
    const auto t0 = Clock::now();
    std::size_t seen = 0;
    while (running) {
      const std::string got = sse.read("\x01never", std::chrono::milliseconds(50));
      for (std::size_t at = got.find(": heartbeat", seen); at != std::string::npos;
           at = got.find(": heartbeat", at + 1)) {
        beats.push_back(ms_since(t0));
        seen = at + 1;
      }
    }
  });
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::vector<double> info_ms;
  int failed = 0;
  const auto end = Clock::now() + std::chrono::seconds(seconds_held);
  while (Clock::now() < end) {
    httplib::Client c("127.0.0.1", server.port());
    c.set_connection_timeout(std::chrono::seconds(10));
    c.set_read_timeout(std::chrono::seconds(10));
    const auto t0 = Clock::now();
    const httplib::Result r = c.Get("/api/info");
    if (r && r->status == 200) {
      info_ms.push_back(ms_since(t0));
    } else {
      ++failed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  running = false;
  trickle.join();
  reader.join();
  std::vector<double> gaps;
  for (std::size_t i = 1; i < beats.size(); ++i) gaps.push_back(beats[i] - beats[i - 1]);
  std::fprintf(stderr, "  GET /api/info: %zu answered, %d failed; median %.1f ms, max %.1f ms\n",
               info_ms.size(), failed, stats_of(info_ms).median, stats_of(info_ms).max);
  return {{"slow_connections", 100},
          {"slow_connections_reopened", reopened},
          {"seconds", seconds_held},
          {"info_ms", to_json(stats_of(info_ms))},
          {"info_failed", failed},
          {"sse_heartbeats", beats.size()},
          {"sse_heartbeat_gap_ms", to_json(stats_of(gaps))}};
}

}  // namespace
}  // namespace dtmpc::testing

int main(int argc, char** argv) {
  using namespace dtmpc::testing;
  int trials = 3;
  std::string json_out, only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--trials" && i + 1 < argc) {
      trials = std::stoi(argv[++i]);
    } else if (a == "--json" && i + 1 < argc) {
      json_out = argv[++i];
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::cerr << "usage: server_bench [--trials N] [--json FILE] "
                   "[--only size|streams|edit|serialize|shutdown|slow]\n";
      return 2;
    }
  }
  TempDir user("bench");
  nlohmann::json report;
  auto part = [&](const char* name) { return only.empty() || only == name; };
  if (part("size")) {
    std::cerr << "event size ...\n";
    report["event_size"] = bench_event_size(user);
  }
  if (part("streams")) {
    std::cerr << "streams vs planner ...\n";
    report["streams"] = bench_clients(user, trials);
  }
  if (part("edit")) {
    std::cerr << "edit -> first plan ...\n";
    report["edit"] = bench_edit(user, 5 * trials);
  }
  if (part("serialize")) {
    std::cerr << "serialization ...\n";
    report["serialize"] = bench_serialize(trials);
  }
  if (part("shutdown")) {
    std::cerr << "shutdown ...\n";
    report["shutdown"] = bench_shutdown(user, trials);
  }
  if (part("slow")) {
    std::cerr << "slow clients ...\n";
    report["slow_clients"] = bench_slow_clients(user, 20);
  }
  report["machine"] = {{"hardware_concurrency", std::thread::hardware_concurrency()}};
  std::cout << report.dump(2) << "\n";
  if (!json_out.empty()) std::ofstream(json_out) << report.dump(2) << "\n";
  return 0;
}
