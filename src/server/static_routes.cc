// GET / and GET /<asset>: the built page (static_files.h), with headers that
// keep it to its own origin; unknown /api/ paths answer JSON 404s.

#include <fstream>
#include <sstream>

#include "api.h"

namespace dtmpc::server::internal {
namespace {

void security_headers(httplib::Response& res) {
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("X-Frame-Options", "DENY");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' data: blob:; style-src 'self' "
                 "'unsafe-inline'; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; "
                 "form-action 'self'");
}

}  // namespace

void register_static_routes(httplib::Server& http, ApiContext& ctx) {
  http.Get(R"(/api/.*)", guarded([](const httplib::Request& req, httplib::Response&) {
             throw ApiError{404, "no API endpoint GET " + req.path};
           }));
  http.Post(R"(/.*)", guarded([](const httplib::Request& req, httplib::Response&) {
              throw ApiError{404, "no API endpoint POST " + req.path};
            }));
  http.Get(R"(/.*)", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
             security_headers(res);
             if (!ctx.files->available() && (req.path == "/" || req.path == "/index.html")) {
               res.status = 503;
               res.set_content(missing_frontend_page(ctx.files->root()),
                               "text/html; charset=utf-8");
               return;
             }
             const std::optional<std::string> file = ctx.files->resolve(req.path);
             if (!file) throw ApiError{404, "not found: " + req.path};
             std::ifstream in(*file, std::ios::binary);
             if (!in.is_open()) throw ApiError{404, "not found: " + req.path};
             std::ostringstream body;
             body << in.rdbuf();
             res.status = 200;
             res.set_header("Cache-Control", "no-cache");
             res.set_content(body.str(), StaticFiles::mime_type(*file));
           }));
}

}  // namespace dtmpc::server::internal
