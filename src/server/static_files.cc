#include "dtmpc/server/static_files.h"

#include <array>
#include <filesystem>
#include <utility>

namespace dtmpc::server {

namespace fs = std::filesystem;

StaticFiles::StaticFiles(std::string root) : root_(std::move(root)) {}

bool StaticFiles::available() const {
  std::error_code ec;
  return fs::is_regular_file(fs::path(root_) / "index.html", ec);
}

std::optional<std::string> StaticFiles::resolve(std::string_view request_path) const {
  if (request_path.empty() || request_path.front() != '/') return std::nullopt;
  if (request_path.find('\0') != std::string_view::npos ||
      request_path.find('\\') != std::string_view::npos) {
    return std::nullopt;
  }
  fs::path relative;
  size_t start = 1;
  while (start <= request_path.size()) {
    size_t end = request_path.find('/', start);
    if (end == std::string_view::npos) end = request_path.size();
    const std::string_view segment = request_path.substr(start, end - start);
    if (!segment.empty()) {
      if (segment.front() == '.') return std::nullopt;  // "..", ".git", ".env"
      relative /= std::string(segment);
    }
    start = end + 1;
  }
  if (relative.empty()) relative = "index.html";
  std::error_code ec;
  const fs::path root = fs::canonical(root_, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(root / relative, ec);
  if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
  // Symlinks inside the root may not lead out of it.
  const std::string r = root.string() + "/";
  if (file.string().compare(0, r.size(), r) != 0) return std::nullopt;
  return file.string();
}

std::string StaticFiles::mime_type(std::string_view file) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 14> kTypes = {{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".ico", "image/x-icon"},
      {".woff2", "font/woff2"},
      {".woff", "font/woff"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"},
  }};
  for (const auto& [ext, type] : kTypes) {
    if (file.size() >= ext.size() && file.substr(file.size() - ext.size()) == ext) {
      return std::string(type);
    }
  }
  return "application/octet-stream";
}

std::string missing_frontend_page(const std::string& root) {
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<title>dtmpc dashboard: front end not built</title></head><body>\n"
         "<h1>The dashboard's front end has not been built</h1>\n"
         "<p>dtmpc serve looked for <code>index.html</code> in <code>" +
         root +
         "</code> and did not find it. The API under <code>/api/</code> works without it.</p>\n"
         "<p>Build it from the repository root with</p>\n"
         "<pre>bash scripts/run.sh</pre>\n"
         "<p>or by hand: <code>cd web &amp;&amp; npm ci &amp;&amp; npm run build</code>, then "
         "restart <code>dtmpc serve</code> (or pass <code>--web-dir DIR</code>).</p>\n"
         "</body></html>\n";
}

}  // namespace dtmpc::server
