// The request filter's decisions (http_security.h), without a server.

#include "dtmpc/server/http_security.h"

#include <gtest/gtest.h>

namespace dtmpc::server {
namespace {

RequestFacts request(std::string method, std::string host, std::string path = "/api/info") {
  RequestFacts r;
  r.method = std::move(method);
  r.host = std::move(host);
  r.path = std::move(path);
  return r;
}

TEST(HttpSecurityTest, LoopbackHostsOnlyByDefault) {
  SecurityPolicy p;
  p.port = 8080;
  EXPECT_TRUE(host_allowed("127.0.0.1:8080", p));
  EXPECT_TRUE(host_allowed("localhost:8080", p));
  EXPECT_TRUE(host_allowed("LOCALHOST:8080", p));
  EXPECT_TRUE(host_allowed("[::1]:8080", p));
  EXPECT_FALSE(host_allowed("127.0.0.1:8081", p));
  EXPECT_FALSE(host_allowed("127.0.0.1", p));  // port 80 implied
  EXPECT_FALSE(host_allowed("evil.example:8080", p));
  EXPECT_FALSE(host_allowed("192.168.1.5:8080", p));
  EXPECT_FALSE(host_allowed("localhost.evil.example:8080", p));
  EXPECT_FALSE(host_allowed("[::1:8080", p));
  EXPECT_FALSE(host_allowed("", p));
}

TEST(HttpSecurityTest, WidenedBindAcceptsIpLiteralsAndNamedHosts) {
  SecurityPolicy p;
  p.port = 8080;
  p.widened = true;
  p.allowed_hosts = {"planner-box"};
  EXPECT_TRUE(host_allowed("192.168.1.5:8080", p));
  EXPECT_TRUE(host_allowed("[fe80::1]:8080", p));
  EXPECT_TRUE(host_allowed("planner-box:8080", p));
  EXPECT_FALSE(host_allowed("evil.example:8080", p));  // DNS rebinding needs a name
}

TEST(HttpSecurityTest, OriginContentTypeAndMethod) {
  SecurityPolicy p;
  p.port = 8080;
  RequestFacts r = request("POST", "127.0.0.1:8080", "/api/runs");
  r.content_type = "application/json";
  EXPECT_FALSE(check_request(r, p));
  r.has_origin = true;
  r.origin = "http://127.0.0.1:8080";
  EXPECT_FALSE(check_request(r, p));
  r.origin = "http://localhost:8080";  // another origin, even if it is the same machine
  ASSERT_TRUE(check_request(r, p));
  EXPECT_EQ(check_request(r, p)->status, 403);
  r.has_origin = false;
  r.content_type = "text/plain;charset=UTF-8";
  ASSERT_TRUE(check_request(r, p));
  EXPECT_EQ(check_request(r, p)->status, 415);
  r.content_type = "Application/JSON ; charset=utf-8";
  EXPECT_FALSE(check_request(r, p));
  EXPECT_EQ(check_request(request("PUT", "127.0.0.1:8080"), p)->status, 405);
  EXPECT_EQ(check_request(request("OPTIONS", "127.0.0.1:8080"), p)->status, 405);
  EXPECT_EQ(check_request(request("GET", ""), p)->status, 400);
  RequestFacts cross = request("GET", "127.0.0.1:8080");
  cross.sec_fetch_site = "cross-site";
  EXPECT_EQ(check_request(cross, p)->status, 403);
  cross.path = "/";  // a link from another site may open the page itself
  EXPECT_FALSE(check_request(cross, p));
}

TEST(HttpSecurityTest, LoopbackAddresses) {
  EXPECT_TRUE(is_loopback_address("127.0.0.1"));
  EXPECT_TRUE(is_loopback_address("127.1.2.3"));
  EXPECT_TRUE(is_loopback_address("::1"));
  EXPECT_TRUE(is_loopback_address("localhost"));
  EXPECT_FALSE(is_loopback_address("0.0.0.0"));
  EXPECT_FALSE(is_loopback_address("::"));
  EXPECT_FALSE(is_loopback_address("192.168.0.1"));
}

}  // namespace
}  // namespace dtmpc::server
