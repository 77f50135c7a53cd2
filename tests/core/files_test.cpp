#include <gtest/gtest.h>

#include <filesystem>

#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "temp_dir.hpp"

using namespace solspace;

TEST(Files, AtomicWriteCreatesDirectoriesAndLeavesNoTemporaries) {
  test::TempDir dir;
  const auto p = dir / "a/b/out.txt";
  write_file_atomically(p, "hello");
  write_file_atomically(p, "world");
  EXPECT_EQ(read_file(p), "world");
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1U);
}

TEST(Files, FailedWriteKeepsTheOldFile) {
  test::TempDir dir;
  const auto p = dir / "out.txt";
  write_file_atomically(p, "old");
  // A directory where the file's temporary would go makes the write fail.
  EXPECT_THROW(write_file_atomically(dir / "out.txt/inner", "new"), RuntimeError);
  EXPECT_EQ(read_file(p), "old");
}

TEST(Files, ReadingAMissingFileIsAnInputError) {
  EXPECT_THROW(read_file("/nonexistent/solspace/file"), InputError);
}
