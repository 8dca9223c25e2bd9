// The shared temporary directory: fresh, distinct, writable, and gone with its contents.
#include "flip_test/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace flip_test {
namespace {

TEST(TempDirTest, TwoDirectoriesAreDistinctAndRemovedWithTheirContents) {
  std::filesystem::path first;
  std::filesystem::path nested;
  {
    TempDir a("temp_dir_test");
    TempDir b("temp_dir_test");
    first = a.path();
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(std::filesystem::is_directory(a.path()));
    EXPECT_TRUE(std::filesystem::is_empty(a.path()));
    nested = a / "sub";
    std::filesystem::create_directories(nested);
    a.write("sub/x.txt", "hello");
    std::ifstream in(a.file("sub/x.txt"));
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), "hello");
  }
  EXPECT_FALSE(std::filesystem::exists(first));
  EXPECT_FALSE(std::filesystem::exists(nested));
}

TEST(TempDirTest, ThePrefixNamesTheDirectory) {
  TempDir d("named");
  EXPECT_EQ(d.path().filename().string().rfind("flip_named_", 0), 0u) << d.path();
  EXPECT_EQ(d.path().parent_path(), std::filesystem::temp_directory_path());
}

}  // namespace
}  // namespace flip_test
