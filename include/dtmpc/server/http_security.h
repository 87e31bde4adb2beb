#pragma once
// The dashboard's request filter (docs/dashboard.md, "Security model"). It
// runs before routing, on the request line and headers only (the body has
// not been read yet), and refuses:
//   - a Host header that is not the server's (DNS rebinding: a hostile page
//     whose name resolves to 127.0.0.1 sends its own name as Host): by
//     default only 127.0.0.1, localhost and [::1] with the server's port;
//     a server bound to another address also accepts IP literals (DNS
//     rebinding needs a name) and the names given with --allow-host;
//   - an Origin header other than the server's own origin (cross-site
//     fetches, EventSource and form posts), and for /api/ paths a
//     Sec-Fetch-Site of "cross-site" (no CORS headers are ever sent);
//   - a state-changing method (POST) whose Content-Type is not
//     application/json (an HTML form or a "simple" cross-origin fetch cannot
//     send that type without a CORS preflight, which is refused);
//   - methods other than GET, HEAD and POST.
// Requests without an Origin header (curl, scripts) pass the origin check:
// browsers always send Origin on cross-origin and on POST requests.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dtmpc::server {

struct SecurityPolicy {
  int port = 8080;  ///< the port the server listens on (part of an accepted Host)
  /// The server is bound to a non-loopback address: IP-literal Hosts are accepted too.
  bool widened = false;
  std::vector<std::string> allowed_hosts;  ///< extra host names (without port)
};

/// A refusal: HTTP status and the reason (the body's "error").
struct Refusal {
  int status = 403;
  std::string reason;
};

/// The request facts the filter looks at; absent headers are empty.
struct RequestFacts {
  std::string method;
  std::string path;
  std::string host;
  std::string origin;
  std::string sec_fetch_site;
  std::string content_type;
  bool has_origin = false;
};

/// nullopt when the request may proceed.
std::optional<Refusal> check_request(const RequestFacts& request, const SecurityPolicy& policy);

/// Whether `host_header` ("name:port", "[v6]:port") names this server.
bool host_allowed(std::string_view host_header, const SecurityPolicy& policy);

/// Whether `address` is a loopback address literal (127.0.0.0/8, ::1) or "localhost".
bool is_loopback_address(std::string_view address);

}  // namespace dtmpc::server
