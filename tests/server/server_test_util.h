#pragma once
// Test helpers for the dashboard server: start the real `dtmpc serve` on
// 127.0.0.1 port 0 as a child process (it prints the port), talk to it with
// cpp-httplib's client, raw sockets (exact request bytes, abrupt closes) and
// an SSE reader; stop it by pid (SIGTERM, then SIGKILL if it hangs, which
// fails the test).

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace dtmpc::testing {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("dtmpc_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

/// `dtmpc serve --port 0 ...` as a child process.
class ServerProcess {
 public:
  /// The dtmpc binary to start: the build's, or $DTMPC_SERVE_BINARY when set (to run a test
  /// or the benchmark against another build, e.g. one without a fix).
  static inline std::string binary =
      std::getenv("DTMPC_SERVE_BINARY") ? std::getenv("DTMPC_SERVE_BINARY") : DTMPC_BINARY;

  explicit ServerProcess(std::vector<std::string> args) {
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe failed");
    args.insert(args.begin(), {binary, "serve", "--port", "0", "--bind", "127.0.0.1"});
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      std::perror("execv");
      ::_exit(127);
    }
    ::close(out[1]);
    out_fd_ = out[0];
    // Wait for "dtmpc serve: http://127.0.0.1:PORT/".
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (port_ <= 0 && Clock::now() < deadline) {
      if (!read_output(std::chrono::milliseconds(100))) break;
      const auto at = output_.find("http://127.0.0.1:");
      if (at != std::string::npos && output_.find('\n', at) != std::string::npos) {
        port_ = std::stoi(output_.substr(at + 17));
      }
    }
    if (port_ <= 0) {
      stop();
      throw std::runtime_error("dtmpc serve did not print its URL; output: " + output_);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() { stop(); }

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string base() const { return "127.0.0.1:" + std::to_string(port_); }

  httplib::Client client(int timeout_s = 30) const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(std::chrono::seconds(5));
    c.set_read_timeout(std::chrono::seconds(timeout_s));
    c.set_write_timeout(std::chrono::seconds(5));
    return c;
  }

  /// Sends `sig` and waits up to `timeout` for the exit; returns the wait
  /// status, or nullopt if it had to be killed (a hang).
  std::optional<int> signal_and_wait(int sig, std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return exit_status_;
    ::kill(pid_, sig);
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        drain_output();
        exit_status_ = status;
        return status;
      }
      if (Clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        return std::nullopt;
      }
      read_output(std::chrono::milliseconds(5));
    }
  }
  void stop() {
    if (pid_ > 0) signal_and_wait(SIGTERM, std::chrono::seconds(10));
    if (out_fd_ >= 0) ::close(out_fd_);
    out_fd_ = -1;
  }
  const std::string& output() {
    read_output(std::chrono::milliseconds(0));
    return output_;
  }

 private:
  bool read_output(std::chrono::milliseconds wait) {
    if (out_fd_ < 0) return false;
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(wait.count())) <= 0) return true;
    char buf[4096];
    const ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n <= 0) return false;
    output_.append(buf, static_cast<size_t>(n));
    return true;
  }
  void drain_output() {
    while (read_output(std::chrono::milliseconds(0))) {
      pollfd p{out_fd_, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) break;
    }
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int port_ = -1;
  std::string output_;
  std::optional<int> exit_status_;
};

/// A raw TCP connection to 127.0.0.1:port (exact request bytes, abrupt close).
class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error("connect failed");
    }
  }
  ~RawConnection() { close(); }
  void send(const std::string& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return;
      done += static_cast<size_t>(n);
    }
  }
  /// Reads until `until` appears, the peer closes, or `timeout` passes.
  std::string read(const std::string& until, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (received_.find(until) == std::string::npos && Clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[8192];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      received_.append(buf, static_cast<size_t>(n));
    }
    return received_;
  }
  /// Whether bytes or the peer's close are waiting to be read (no wait).
  bool readable_now() const {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
  }
  /// Closes with a reset (SO_LINGER 0): the peer sees the connection vanish.
  void reset() {
    linger l{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    close();
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
  std::string received_;
};

/// One request over a raw connection; returns the whole response text.
inline std::string raw_request(int port, const std::string& request) {
  RawConnection c(port);
  c.send(request);
  return c.read("\r\n\r\n", std::chrono::seconds(10)) +
         c.read("\x01never", std::chrono::milliseconds(300));
}

/// Status code of a raw HTTP response ("HTTP/1.1 404 Not Found" -> 404).
inline int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return -1;
  return std::stoi(response.substr(9, 3));
}

struct SseEvent {
  std::string id;  ///< "" when the event had no id: line
  std::string type = "message";
  std::string data;
};

/// Incremental parser of a text/event-stream body.
class SseParser {
 public:
  /// Feeds bytes; complete events are appended to events().
  void feed(const char* data, size_t len) {
    buffer_.append(data, len);
    size_t end;
    while ((end = buffer_.find("\n\n")) != std::string::npos) {
      const std::string block = buffer_.substr(0, end);
      buffer_.erase(0, end + 2);
      SseEvent e;
      bool any = false;
      size_t start = 0;
      while (start <= block.size()) {
        size_t nl = block.find('\n', start);
        if (nl == std::string::npos) nl = block.size();
        const std::string line = block.substr(start, nl - start);
        start = nl + 1;
        if (line.empty() || line[0] == ':') {
          if (!line.empty()) ++comments_;
          continue;
        }
        const size_t colon = line.find(':');
        const std::string field = line.substr(0, colon);
        std::string value = colon == std::string::npos ? "" : line.substr(colon + 1);
        if (!value.empty() && value[0] == ' ') value.erase(0, 1);
        if (field == "id") e.id = value, any = true;
        if (field == "event") e.type = value, any = true;
        if (field == "data") e.data += value, any = true;
      }
      if (any && e.type != "message") events_.push_back(e);
      if (any && e.type == "message" && !e.data.empty()) events_.push_back(e);
    }
  }
  const std::vector<SseEvent>& events() const { return events_; }
  int comments() const { return comments_; }

 private:
  std::string buffer_;
  std::vector<SseEvent> events_;
  int comments_ = 0;
};

/// Reads /api/events (optionally resuming after `last_event_id`) until
/// `done(events)` is true or `timeout` passes; returns the events.
inline std::vector<SseEvent> read_events(
    const ServerProcess& server, const std::function<bool(const std::vector<SseEvent>&)>& done,
    std::chrono::seconds timeout, std::optional<std::uint64_t> last_event_id = std::nullopt) {
  httplib::Client c = server.client(static_cast<int>(timeout.count()));
  httplib::Headers headers;
  if (last_event_id) headers.emplace("Last-Event-ID", std::to_string(*last_event_id));
  SseParser parser;
  const auto deadline = Clock::now() + timeout;
  c.Get("/api/events", headers, [&](const char* data, size_t len) {
    parser.feed(data, len);
    return !done(parser.events()) && Clock::now() < deadline;
  });
  return parser.events();
}

/// Polls `probe` every 20 ms until it is true or `timeout` passes.
inline bool eventually(const std::function<bool()>& probe, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (probe()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return probe();
}

inline nlohmann::json get_json(const ServerProcess& server, const std::string& path) {
  httplib::Client c = server.client();
  const httplib::Result r = c.Get(path.c_str());
  if (!r) throw std::runtime_error("GET " + path + " failed: " + httplib::to_string(r.error()));
  return nlohmann::json::parse(r->body);
}

inline httplib::Result post_json(const ServerProcess& server, const std::string& path,
                                 const nlohmann::json& body) {
  httplib::Client c = server.client();
  return c.Post(path.c_str(), body.dump(), "application/json");
}

}  // namespace dtmpc::testing
