#pragma once
// The page's files: only regular files below the built web assets directory
// (web/dist by default), never a directory listing, never a path outside it.
// A request path is refused before any file system access when it has a
// ".." segment, a segment starting with '.', a backslash or a NUL; what is
// left must resolve (symlinks followed) to a regular file inside the root.

#include <optional>
#include <string>
#include <string_view>

namespace dtmpc::server {

class StaticFiles {
 public:
  /// `root` need not exist (then nothing is served and available() is false).
  explicit StaticFiles(std::string root);

  const std::string& root() const { return root_; }
  /// The root holds index.html (the front end has been built).
  bool available() const;

  /// The file that answers `request_path` ("/" is index.html), or nullopt.
  std::optional<std::string> resolve(std::string_view request_path) const;

  /// Content-Type for a file name by its extension (application/octet-stream
  /// when unknown).
  static std::string mime_type(std::string_view file);

 private:
  std::string root_;
};

/// The HTML page GET / answers with when the front end has not been built:
/// where the server looked and the commands that build it.
std::string missing_frontend_page(const std::string& root);

}  // namespace dtmpc::server
