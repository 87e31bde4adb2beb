#include "dtmpc/server/connection_gate.h"

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

namespace dtmpc::server {
namespace {

using Clock = std::chrono::steady_clock;

/// The peer's address without the port ("127.0.0.1", "::1"); "" if unknown.
std::string peer_address(int fd) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return "";
  char buf[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in&>(a).sin_addr, buf, sizeof buf);
  } else if (a.ss_family == AF_INET6) {
    ::inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6&>(a).sin6_addr, buf, sizeof buf);
  }
  return buf;
}

/// Writes a short complete response without waiting (the connection is closed
/// right after; what the socket cannot take now is dropped).
void answer_and_close(int fd, int status, std::string_view reason, std::string_view message,
                      bool retry_after) {
  const std::string body = std::string("{\"error\": \"") + std::string(message) + "\"}";
  std::string text = "HTTP/1.1 " + std::to_string(status) + " " + std::string(reason) +
                     "\r\nContent-Type: application/json\r\nConnection: close\r\n";
  if (retry_after) text += "Retry-After: 2\r\n";
  text += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  [[maybe_unused]] const ssize_t n =
      ::send(fd, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  ::shutdown(fd, SHUT_RDWR);
  ::close(fd);
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

/// Content-Length and Transfer-Encoding of a header block (request line first).
struct BodyFacts {
  long long content_length = 0;   ///< 0 when absent or not a plain number
  bool chunked_or_other = false;  ///< Transfer-Encoding present
  bool expect = false;            ///< Expect (100-continue): the body follows our answer
};

BodyFacts body_facts(std::string_view head) {
  BodyFacts f;
  size_t pos = head.find("\r\n");
  while (pos != std::string_view::npos && pos + 2 < head.size()) {
    const size_t start = pos + 2;
    const size_t end = head.find("\r\n", start);
    if (end == std::string_view::npos || end == start) break;
    const std::string_view line = head.substr(start, end - start);
    const size_t colon = line.find(':');
    if (colon != std::string_view::npos) {
      const std::string_view name = line.substr(0, colon);
      std::string_view value = line.substr(colon + 1);
      while (!value.empty() && (value.front() == ' ' || value.front() == '\t'))
        value.remove_prefix(1);
      while (!value.empty() && (value.back() == ' ' || value.back() == '\t'))
        value.remove_suffix(1);
      if (iequals(name, "Transfer-Encoding")) f.chunked_or_other = true;
      if (iequals(name, "Expect")) f.expect = true;
      if (iequals(name, "Content-Length")) {
        long long n = 0;
        bool ok = !value.empty() && value.size() <= 18;
        for (char c : value) {
          if (c < '0' || c > '9') ok = false;
          n = n * 10 + (c - '0');
        }
        f.content_length = ok ? n : 0;  // httplib answers a bad length itself
      }
    }
    pos = end;
  }
  return f;
}

}  // namespace

struct ConnectionGate::Impl {
  struct Conn {
    std::string peer;
    Clock::time_point deadline;
    bool fresh = true;      ///< not yet served: the deadline runs from its acceptance
    bool received = false;  ///< a byte of the current request has arrived
    bool held = true;       ///< in the gate (false: with a connection thread)
    int requests = 0;       ///< requests served so far
  };

  GateOptions options;
  Serve serve;
  int epoll_fd = -1;
  int wake_fd = -1;
  std::thread gate_thread;

  mutable std::mutex mutex;
  bool stopping = false;
  std::map<int, Conn> conns;
  std::map<std::string, std::size_t> per_peer;
  GateStats counters;

  // connection threads
  std::mutex work_mutex;
  std::condition_variable work_cv;
  std::deque<GatedRequest> work;
  bool work_stop = false;
  std::vector<std::thread> workers;
  bool stopped = false;

  void wake() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
  }

  /// Removes `fd` from the books (mutex held); the caller closes it.
  void forget_locked(int fd) {
    const auto it = conns.find(fd);
    if (it == conns.end()) return;
    const auto p = per_peer.find(it->second.peer);
    if (p != per_peer.end() && --p->second == 0) per_peer.erase(p);
    conns.erase(it);
  }

  void watch(int fd) {
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLET;
    ev.data.fd = fd;
    ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev);
  }

  void drop_locked(int fd) {
    ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
    forget_locked(fd);
    ::shutdown(fd, SHUT_RDWR);
    ::close(fd);
  }

  /// A held connection became readable: is its request complete?
  void inspect_locked(int fd, Conn& c, std::vector<char>& buf) {
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), MSG_PEEK | MSG_DONTWAIT);
    if (n == 0) return drop_locked(fd);  // the peer closed
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      return drop_locked(fd);
    }
    if (!c.received) {
      c.received = true;
      // a kept-alive connection's next request: its deadline starts now
      if (!c.fresh) c.deadline = Clock::now() + options.request_deadline;
    }
    const std::string_view data(buf.data(), static_cast<size_t>(n));
    const size_t end = data.substr(0, options.max_header_bytes).find("\r\n\r\n");
    if (end == std::string_view::npos) {
      if (static_cast<size_t>(n) >= options.max_header_bytes) {
        ++counters.oversized;
        ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
        forget_locked(fd);
        answer_and_close(fd, 431, "Request Header Fields Too Large",
                         "request header block larger than " +
                             std::to_string(options.max_header_bytes) + " bytes",
                         false);
      }
      return;  // wait for the rest of the header block
    }
    GatedRequest r;
    r.fd = fd;
    r.deadline = c.deadline;
    r.header_bytes = end + 4;
    const BodyFacts body = body_facts(data.substr(0, end + 2));
    r.content_length = body.chunked_or_other ? -1 : body.content_length;
    // a small body is waited for here; a large, chunked or expected one is
    // read by the connection thread against the same deadline
    if (!body.chunked_or_other && !body.expect &&
        static_cast<size_t>(body.content_length) <= options.peek_body_bytes) {
      if (static_cast<size_t>(n) < r.header_bytes + static_cast<size_t>(body.content_length)) {
        return;
      }
      r.body_present = true;
    }
    ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
    c.held = false;
    r.request_number = c.requests + 1;
    r.last_request = r.request_number >= options.keep_alive_max_requests;
    ++counters.served;
    {
      std::lock_guard lock(work_mutex);
      work.push_back(r);
    }
    work_cv.notify_one();
  }

  void expire_locked(Clock::time_point now) {
    std::vector<int> expired;
    for (const auto& [fd, c] : conns) {
      if (c.held && c.deadline <= now) expired.push_back(fd);
    }
    for (int fd : expired) {
      const bool received = conns.at(fd).received;
      ++counters.timed_out;
      ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
      forget_locked(fd);
      if (received) {
        answer_and_close(fd, 408, "Request Timeout",
                         "the request was not complete within " +
                             std::to_string(options.request_deadline.count()) + " ms",
                         false);
      } else {
        ::shutdown(fd, SHUT_RDWR);
        ::close(fd);
      }
    }
  }

  void gate_loop() {
    std::vector<char> buf(options.max_header_bytes + options.peek_body_bytes);
    epoll_event events[64];
    for (;;) {
      int timeout_ms = 1000;
      {
        std::lock_guard lock(mutex);
        if (stopping) break;
        const Clock::time_point now = Clock::now();
        for (const auto& [fd, c] : conns) {
          if (!c.held) continue;
          const auto left = std::chrono::ceil<std::chrono::milliseconds>(c.deadline - now).count();
          timeout_ms = static_cast<int>(std::clamp<long long>(left, 0, timeout_ms));
        }
      }
      const int n = ::epoll_wait(epoll_fd, events, 64, timeout_ms);
      std::lock_guard lock(mutex);
      if (stopping) break;
      for (int i = 0; i < n; ++i) {
        const int fd = events[i].data.fd;
        if (fd == wake_fd) {
          std::uint64_t v = 0;
          [[maybe_unused]] const ssize_t r = ::read(wake_fd, &v, sizeof v);
          continue;
        }
        const auto it = conns.find(fd);
        if (it == conns.end() || !it->second.held) continue;
        inspect_locked(fd, it->second, buf);
      }
      expire_locked(Clock::now());
    }
    std::lock_guard lock(mutex);
    std::vector<int> held;
    for (const auto& [fd, c] : conns) {
      if (c.held) held.push_back(fd);
    }
    for (int fd : held) drop_locked(fd);
  }

  void worker_loop() {
    for (;;) {
      GatedRequest r;
      {
        std::unique_lock lock(work_mutex);
        work_cv.wait(lock, [&] { return work_stop || !work.empty(); });
        if (work.empty()) return;  // stopping and nothing left
        r = work.front();
        work.pop_front();
      }
      bool keep = false;
      bool stop_now = false;
      {
        std::lock_guard lock(mutex);
        stop_now = stopping;
      }
      if (!stop_now) {
        try {
          keep = serve(r) && !r.last_request;
        } catch (...) {
          keep = false;  // a handler bug: this connection only
        }
      }
      std::lock_guard lock(mutex);
      const auto it = conns.find(r.fd);
      if (it == conns.end()) continue;  // not ours any more (cannot happen: the thread owns it)
      if (keep && !stopping) {
        Conn& c = it->second;
        c.held = true;
        c.fresh = false;
        c.received = false;
        c.requests = r.request_number;
        c.deadline = Clock::now() + options.keep_alive_timeout;
        watch(r.fd);  // already-arrived bytes of the next request are reported at once
        wake();       // the gate recomputes its wait
      } else {
        forget_locked(r.fd);
        ::shutdown(r.fd, SHUT_RDWR);
        ::close(r.fd);
      }
    }
  }
};

ConnectionGate::ConnectionGate(GateOptions options, std::size_t threads, Serve serve)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.serve = std::move(serve);
  m.epoll_fd = ::epoll_create1(EPOLL_CLOEXEC);
  m.wake_fd = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (m.epoll_fd < 0 || m.wake_fd < 0) {
    if (m.epoll_fd >= 0) ::close(m.epoll_fd);
    if (m.wake_fd >= 0) ::close(m.wake_fd);
    throw std::runtime_error(std::string("connection gate: ") + std::strerror(errno));
  }
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = m.wake_fd;
  ::epoll_ctl(m.epoll_fd, EPOLL_CTL_ADD, m.wake_fd, &ev);
  m.gate_thread = std::thread([&m] { m.gate_loop(); });
  for (std::size_t i = 0; i < std::max<std::size_t>(threads, 1); ++i) {
    m.workers.emplace_back([&m] { m.worker_loop(); });
  }
}

ConnectionGate::~ConnectionGate() { stop(); }

void ConnectionGate::admit(int fd) {
  Impl& m = *impl_;
  const std::string peer = peer_address(fd);
  std::lock_guard lock(m.mutex);
  if (m.stopping) {
    ::shutdown(fd, SHUT_RDWR);
    ::close(fd);
    return;
  }
  std::size_t& from_peer = m.per_peer[peer];
  if (m.conns.size() >= m.options.max_connections ||
      from_peer >= m.options.max_connections_per_client) {
    const bool total = m.conns.size() >= m.options.max_connections;
    if (from_peer == 0) m.per_peer.erase(peer);
    ++m.counters.refused;
    answer_and_close(fd, 503, "Service Unavailable",
                     total ? "too many open connections (at most " +
                                 std::to_string(m.options.max_connections) + ")"
                           : "too many open connections from " + peer + " (at most " +
                                 std::to_string(m.options.max_connections_per_client) + ")",
                     true);
    return;
  }
  ++from_peer;
  Impl::Conn c;
  c.peer = peer;
  c.deadline = Clock::now() + m.options.request_deadline;
  m.conns.emplace(fd, std::move(c));
  m.watch(fd);
  m.wake();
}

void ConnectionGate::stop() {
  Impl& m = *impl_;
  {
    std::lock_guard lock(m.mutex);
    if (m.stopped) return;
    m.stopped = true;
    m.stopping = true;
  }
  m.wake();
  if (m.gate_thread.joinable()) m.gate_thread.join();
  {
    std::lock_guard lock(m.work_mutex);
    m.work_stop = true;
  }
  m.work_cv.notify_all();
  for (std::thread& t : m.workers) t.join();
  ::close(m.epoll_fd);
  ::close(m.wake_fd);
}

GateStats ConnectionGate::stats() const {
  const Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  GateStats s = m.counters;
  s.open = m.conns.size();
  s.held = static_cast<std::size_t>(
      std::count_if(m.conns.begin(), m.conns.end(), [](const auto& e) { return e.second.held; }));
  return s;
}

const GateOptions& ConnectionGate::options() const { return impl_->options; }

}  // namespace dtmpc::server
