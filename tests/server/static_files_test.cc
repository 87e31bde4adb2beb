// StaticFiles::resolve: files below the root only.

#include "dtmpc/server/static_files.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace dtmpc::server {
namespace {

namespace fs = std::filesystem;

TEST(StaticFilesTest, ResolvesOnlyRegularFilesInsideTheRoot) {
  const fs::path dir = fs::temp_directory_path() / ("dtmpc_static_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "web" / "js");
  std::ofstream(dir / "web" / "index.html") << "x";
  std::ofstream(dir / "web" / "js" / "main.js") << "x";
  std::ofstream(dir / "outside.txt") << "x";
  fs::create_symlink(dir / "outside.txt", dir / "web" / "escape.txt");
  fs::create_symlink(dir / "web" / "js" / "main.js", dir / "web" / "alias.js");
  const StaticFiles files((dir / "web").string());
  EXPECT_TRUE(files.available());
  const std::string root = fs::canonical(dir / "web").string();
  EXPECT_EQ(files.resolve("/"), root + "/index.html");
  EXPECT_EQ(files.resolve("/js/main.js"), root + "/js/main.js");
  EXPECT_EQ(files.resolve("/js//main.js"), root + "/js/main.js");
  EXPECT_EQ(files.resolve("/alias.js"), root + "/js/main.js");  // a link inside the root is fine
  EXPECT_FALSE(files.resolve("/escape.txt"));
  EXPECT_FALSE(files.resolve("/../outside.txt"));
  EXPECT_FALSE(files.resolve("/js/../../outside.txt"));
  EXPECT_FALSE(files.resolve("/js"));
  EXPECT_FALSE(files.resolve("/js\\main.js"));
  EXPECT_FALSE(files.resolve(std::string_view("/index.html\0x", 13)));
  EXPECT_FALSE(files.resolve("js/main.js"));
  EXPECT_FALSE(files.resolve("/missing.js"));
  EXPECT_EQ(StaticFiles::mime_type("a/b.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(StaticFiles::mime_type("x.unknown"), "application/octet-stream");
  EXPECT_FALSE(StaticFiles((dir / "nothing").string()).available());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dtmpc::server
