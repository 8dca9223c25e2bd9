// Stale Fast DDS shared-memory files are removed; files a live process holds open or maps, and
// files that are not Fast DDS's, are kept.
#include "flip/launch/shm_cleaner.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <fstream>
#include <set>

namespace flip::launch {
namespace {

TEST(ShmCleanerTest, RecognisesFastDdsNames) {
  EXPECT_TRUE(isFastDdsShmName("fastrtps_port7411"));
  EXPECT_TRUE(isFastDdsShmName("fastrtps_0a1b2c"));
  EXPECT_TRUE(isFastDdsShmName("sem.fastrtps_port7411_mutex"));
  EXPECT_TRUE(isFastDdsShmName("fast_datasharing_01.0f.aa"));
  EXPECT_FALSE(isFastDdsShmName("sem.other"));
  EXPECT_FALSE(isFastDdsShmName("my_fastrtps_copy"));
}

TEST(ShmCleanerTest, RemovesOnlyStaleFastDdsFilesThatAppearedDuringTheRun) {
  const flip_test::TempDir temp("shm");
  const auto dir = std::filesystem::canonical(temp.path());
  std::ofstream(dir / "fastrtps_older_run") << "x";  // another run's: there before this one
  const std::set<std::string> before = shmSnapshot(dir);
  EXPECT_EQ(before, std::set<std::string>{"fastrtps_older_run"});
  for (const char* name : {"fastrtps_stale", "fast_datasharing_stale", "fastrtps_open",
                           "fastrtps_mapped", "unrelated"}) {
    std::ofstream(dir / name) << std::string(4096, 'x');
  }
  const int open_fd = ::open((dir / "fastrtps_open").c_str(), O_RDONLY);
  const int map_fd = ::open((dir / "fastrtps_mapped").c_str(), O_RDONLY);
  void* mapped = mmap(nullptr, 4096, PROT_READ, MAP_SHARED, map_fd, 0);
  ::close(map_fd);  // only the mapping keeps it in use now
  ASSERT_NE(mapped, MAP_FAILED);

  const ShmCleanReport report = cleanStaleShm(before, dir);
  EXPECT_EQ(report.removed, 2);
  EXPECT_EQ(report.in_use, 2);
  EXPECT_TRUE(report.errors.empty());
  EXPECT_FALSE(std::filesystem::exists(dir / "fastrtps_stale"));
  EXPECT_FALSE(std::filesystem::exists(dir / "fast_datasharing_stale"));
  EXPECT_TRUE(std::filesystem::exists(dir / "fastrtps_open"));
  EXPECT_TRUE(std::filesystem::exists(dir / "fastrtps_mapped"));
  EXPECT_TRUE(std::filesystem::exists(dir / "unrelated"));
  EXPECT_TRUE(std::filesystem::exists(dir / "fastrtps_older_run"));

  munmap(mapped, 4096);
  ::close(open_fd);
  EXPECT_EQ(cleanStaleShm(before, dir).removed, 2) << "released files are stale now";
  EXPECT_TRUE(std::filesystem::exists(dir / "fastrtps_older_run"));
}

}  // namespace
}  // namespace flip::launch
