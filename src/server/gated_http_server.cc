#include "gated_http_server.h"

#include <algorithm>
#include <cerrno>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

namespace dtmpc::server::internal {
namespace {

using Clock = std::chrono::steady_clock;

/// Milliseconds left until `deadline` for poll() (0 when past).
int ms_until(Clock::time_point deadline) {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1 << 30));
}

/// Waits for `events` on `fd` until `deadline`; true when ready.
bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, ms_until(deadline));
    if (n > 0) return (p.revents & (events | POLLHUP | POLLERR)) != 0;
    if (n == 0) return false;
    if (errno != EINTR) return false;
  }
}

void address_of(const sockaddr_storage& a, std::string& ip, int& port) {
  char buf[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
    ::inet_ntop(AF_INET, &v4.sin_addr, buf, sizeof buf);
    port = ntohs(v4.sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
    ::inet_ntop(AF_INET6, &v6.sin6_addr, buf, sizeof buf);
    port = ntohs(v6.sin6_port);
  }
  ip = buf;
}

/// The stream of one gated request. Reads: the header block the gate saw is
/// read in one go; after it, at most the body's Content-Length (so a
/// pipelined next request stays in the socket for the gate), every wait
/// ending at the request's deadline. With a Transfer-Encoding the body's end
/// is not known in advance and reads are not bounded: the connection is then
/// closed after the answer. Writes: per write, up to `write_timeout`.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(const GatedRequest& r, std::chrono::milliseconds write_timeout)
      : fd_(r.fd),
        deadline_(r.deadline),
        write_timeout_(write_timeout),
        header_left_(r.header_bytes),
        body_left_(r.content_length),
        bounded_(r.content_length >= 0) {}

  bool is_readable() const override {
    if (buf_off_ < buf_.size()) return true;
    return wait_for(fd_, POLLIN, deadline_);
  }

  bool is_writable() const override {
    return wait_for(fd_, POLLOUT, Clock::now() + write_timeout_) && alive();
  }

  ssize_t read(char* ptr, size_t size) override {
    if (buf_off_ == buf_.size() && header_left_ > 0) {
      // the header block is in the socket (the gate saw it): take it at once
      buf_.resize(header_left_);
      buf_off_ = 0;
      size_t got = 0;
      while (got < buf_.size()) {
        if (!wait_for(fd_, POLLIN, deadline_)) return -1;
        const ssize_t n = ::recv(fd_, buf_.data() + got, buf_.size() - got, 0);
        if (n <= 0) {
          if (n < 0 && errno == EINTR) continue;
          return -1;
        }
        got += static_cast<size_t>(n);
      }
      header_left_ = 0;
    }
    if (buf_off_ < buf_.size()) {
      const size_t n = std::min(size, buf_.size() - buf_off_);
      std::copy_n(buf_.data() + buf_off_, n, ptr);
      buf_off_ += n;
      return static_cast<ssize_t>(n);
    }
    size_t want = size;
    if (bounded_) {
      if (body_left_ <= 0) return 0;  // the request ends here: nothing more is ours to read
      want = std::min<size_t>(want, static_cast<size_t>(body_left_));
    }
    for (;;) {
      if (!wait_for(fd_, POLLIN, deadline_)) return -1;  // the request's deadline
      const ssize_t n = ::recv(fd_, ptr, want, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0 && bounded_) body_left_ -= n;
      return n;
    }
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!wait_for(fd_, POLLOUT, Clock::now() + write_timeout_)) return -1;
    for (;;) {
      const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    ip.clear();
    port = 0;
    if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) address_of(a, ip, port);
  }

  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    ip.clear();
    port = 0;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) address_of(a, ip, port);
  }

  socket_t socket() const override { return fd_; }

  /// Whether the connection may carry another request: the whole body was read.
  bool reusable() const { return bounded_ && body_left_ == 0 && header_left_ == 0; }

 private:
  /// The peer has not closed (a readable socket with nothing to read is closed).
  bool alive() const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return true;
    char c;
    return ::recv(fd_, &c, 1, MSG_PEEK | MSG_DONTWAIT) > 0;
  }

  int fd_;
  Clock::time_point deadline_;
  std::chrono::milliseconds write_timeout_;
  size_t header_left_;
  long long body_left_;
  bool bounded_;
  std::vector<char> buf_;
  size_t buf_off_ = 0;
};

}  // namespace

GatedHttpServer::GatedHttpServer(GateOptions gate, std::size_t threads,
                                 std::chrono::milliseconds write_timeout)
    : write_timeout_(write_timeout) {
  // the accepting thread's queue only hands sockets to the gate
  new_task_queue = [] { return new httplib::ThreadPool(1); };
  gate_ = std::make_unique<ConnectionGate>(gate, threads,
                                           [this](const GatedRequest& r) { return serve(r); });
}

GatedHttpServer::~GatedHttpServer() { stop_gate(); }

void GatedHttpServer::stop_gate() { gate_->stop(); }

GateStats GatedHttpServer::gate_stats() const { return gate_->stats(); }

bool GatedHttpServer::process_and_close_socket(socket_t sock) {
  gate_->admit(sock);
  return true;
}

bool GatedHttpServer::serve(const GatedRequest& r) {
  DeadlineStream stream(r, write_timeout_);
  bool connection_closed = false;
  const bool ok = process_request(stream, r.last_request, connection_closed, nullptr);
  return ok && !connection_closed && stream.reusable();
}

}  // namespace dtmpc::server::internal
