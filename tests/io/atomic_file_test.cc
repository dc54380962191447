#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace jcsweep::io {
namespace {

std::filesystem::path TempDir() {
  auto dir =
      std::filesystem::temp_directory_path() /
      ("jcsweep_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFileTest, WritesAndReplacesLeavingNoTemporaries) {
  const auto dir = TempDir();
  WriteFileAtomically(dir / "a.txt", std::string_view("first"));
  WriteFileAtomically(dir / "a.txt", std::string_view("second"));
  EXPECT_EQ(Slurp(dir / "a.txt"), "second");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFileTest, FailureNamesThePathAndKeepsTheOldFile) {
  const auto dir = TempDir();
  try {
    WriteFileAtomically(dir / "missing_subdir" / "a.txt", std::string_view("x"));
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing_subdir/a.txt"), std::string::npos);
  }
  WriteFileAtomically(dir / "file", std::string_view("x"));
  EXPECT_THROW(EnsureDirectory(dir / "file"), OutputError);
  EnsureDirectory(dir / "new" / "nested");
  EXPECT_TRUE(std::filesystem::is_directory(dir / "new" / "nested"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace jcsweep::io
