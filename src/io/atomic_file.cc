#include "dtmpc/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace dtmpc {

namespace {

/// Writes `content` into a new temporary file next to `path` and publishes it
/// by rename (replace) or link (no_clobber). Returns false only when
/// no_clobber and `path` exists.
bool write_atomically(const std::string& path, const std::string& content, bool no_clobber) {
  auto fail = [&](int err, const std::string& what) {
    throw std::system_error(err, std::generic_category(), "cannot write '" + path + "': " + what);
  };
  const std::filesystem::path target(path);
  if (path.empty() || !target.has_filename()) fail(EINVAL, "not a file name");
  std::filesystem::path dir = target.parent_path();
  if (dir.empty()) dir = ".";

  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = (dir / (target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                  std::to_string(counter.fetch_add(1))))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail(errno, "cannot create temporary file '" + tmp + "'");
  }
  if (fd < 0) fail(EEXIST, "no free temporary file name");

  auto abandon = [&](const std::string& what) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    fail(err, what);
  };
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write to temporary file failed");
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("fsync failed");
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon("close failed");
  if (no_clobber) {
    if (::link(tmp.c_str(), path.c_str()) != 0) {
      if (errno == EEXIST) {
        ::unlink(tmp.c_str());
        return false;
      }
      abandon("link failed");
    }
    ::unlink(tmp.c_str());
  } else if (::rename(tmp.c_str(), path.c_str()) != 0) {
    abandon("rename failed");
  }
  // Make the rename itself durable; best effort.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    (void)::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, content, false);
}

bool write_new_file_atomically(const std::string& path, const std::string& content) {
  return write_atomically(path, content, true);
}

}  // namespace dtmpc
