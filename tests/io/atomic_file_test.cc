// write_new_file_atomically never replaces an existing file; both writers
// leave no temporary file behind.

#include "dtmpc/io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dtmpc_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, NewFileIsCreatedOnceAndNeverReplaced) {
  const std::string path = (dir_ / "a.json").string();
  EXPECT_TRUE(write_new_file_atomically(path, "first\n"));
  EXPECT_EQ(slurp(path), "first\n");
  EXPECT_FALSE(write_new_file_atomically(path, "second\n"));
  EXPECT_EQ(slurp(path), "first\n");
  EXPECT_EQ(entries(), 1) << "a temporary file was left behind";
}

TEST_F(AtomicFileTest, ReplacingWriterOverwrites) {
  const std::string path = (dir_ / "b.json").string();
  write_file_atomically(path, "one");
  write_file_atomically(path, "two");
  EXPECT_EQ(slurp(path), "two");
  EXPECT_EQ(entries(), 1);
}

TEST_F(AtomicFileTest, MissingDirectoryThrowsNamingThePath) {
  const std::string path = (dir_ / "no" / "such" / "c.json").string();
  try {
    write_new_file_atomically(path, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtmpc
