#include "dtmpc/server/http_security.h"

#include <algorithm>
#include <cctype>

#include <arpa/inet.h>

namespace dtmpc::server {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

/// Splits "name:port" / "[v6]:port" into name (brackets removed) and port
/// text; false when malformed.
bool split_host(std::string_view host, std::string* name, std::string* port) {
  if (host.empty()) return false;
  if (host.front() == '[') {
    const size_t close = host.find(']');
    if (close == std::string_view::npos) return false;
    *name = std::string(host.substr(1, close - 1));
    const std::string_view rest = host.substr(close + 1);
    if (rest.empty()) {
      port->clear();
      return true;
    }
    if (rest.front() != ':') return false;
    *port = std::string(rest.substr(1));
    return true;
  }
  const size_t colon = host.rfind(':');
  if (colon == std::string_view::npos) {
    *name = std::string(host);
    port->clear();
  } else {
    *name = std::string(host.substr(0, colon));
    *port = std::string(host.substr(colon + 1));
  }
  return !name->empty() && name->find(':') == std::string::npos;
}

bool is_ip_literal(const std::string& name) {
  unsigned char buf[16];
  return ::inet_pton(AF_INET, name.c_str(), buf) == 1 ||
         ::inet_pton(AF_INET6, name.c_str(), buf) == 1;
}

bool is_state_changing(std::string_view method) { return method == "POST"; }

}  // namespace

bool is_loopback_address(std::string_view address) {
  const std::string a = lower(address);
  if (a == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, a.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, a.c_str(), &v6) == 1) {
    static const in6_addr loopback = IN6ADDR_LOOPBACK_INIT;
    return std::equal(std::begin(v6.s6_addr), std::end(v6.s6_addr), std::begin(loopback.s6_addr));
  }
  return false;
}

bool host_allowed(std::string_view host_header, const SecurityPolicy& policy) {
  std::string name, port;
  if (!split_host(host_header, &name, &port)) return false;
  // Browsers omit the port only for 80; a server on another port always sees it.
  const std::string expected_port = std::to_string(policy.port);
  if (port.empty() ? policy.port != 80 : port != expected_port) return false;
  name = lower(name);
  if (name == "localhost" || name == "127.0.0.1" || name == "::1") return true;
  if (!policy.widened) return false;
  if (is_ip_literal(name)) return true;
  return std::any_of(policy.allowed_hosts.begin(), policy.allowed_hosts.end(),
                     [&](const std::string& h) { return lower(h) == name; });
}

std::optional<Refusal> check_request(const RequestFacts& r, const SecurityPolicy& policy) {
  if (r.method != "GET" && r.method != "HEAD" && r.method != "POST") {
    return Refusal{405, "method " + r.method + " is not allowed (GET, HEAD, POST only; no CORS)"};
  }
  if (r.host.empty()) return Refusal{400, "missing Host header"};
  if (!host_allowed(r.host, policy)) {
    return Refusal{403, "Host '" + r.host +
                            "' is not this server (only loopback names are accepted, "
                            "against DNS rebinding; see --bind and --allow-host)"};
  }
  const bool api = r.path.rfind("/api/", 0) == 0;
  if (r.has_origin && lower(r.origin) != "http://" + lower(r.host)) {
    return Refusal{403, "cross-origin request from '" + r.origin + "' refused (same origin only)"};
  }
  if (api && lower(r.sec_fetch_site) == "cross-site") {
    return Refusal{403, "cross-site request refused (same origin only)"};
  }
  if (is_state_changing(r.method)) {
    const std::string type = lower(r.content_type.substr(0, r.content_type.find(';')));
    std::string trimmed = type;
    trimmed.erase(std::remove_if(trimmed.begin(), trimmed.end(),
                                 [](unsigned char c) { return std::isspace(c); }),
                  trimmed.end());
    if (trimmed != "application/json") {
      return Refusal{415, "Content-Type must be application/json, got '" +
                              (r.content_type.empty() ? std::string("none") : r.content_type) +
                              "'"};
    }
  }
  return std::nullopt;
}

}  // namespace dtmpc::server
