// The tests' child-process helper: exit codes and signals are reported, SIGTERM is what ends a
// running child, and a child's whole process group (a grandchild too) is gone after it.
#include "flip_test/child_process.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <fstream>
#include <sstream>

namespace flip::testing {
namespace {

using namespace std::chrono_literals;

// Running or sleeping; a killed process that waits for its reaper (state Z) counts as gone.
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

TEST(ChildProcessTest, ReportsTheExitCodeAndTheLog) {
  const flip_test::TempDir temp("child");
  const std::filesystem::path log = temp / "child.log";
  ChildProcess child({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, log);
  ASSERT_TRUE(child.started());
  const auto status = child.waitExit(10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 3);
  EXPECT_EQ(status->signal, 0);
  EXPECT_FALSE(status->success());
  EXPECT_EQ(status->describe(), "exit code 3");
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_EQ(text.str(), "out\nerr\n");
}

TEST(ChildProcessTest, AMissingProgramExitsWith127) {
  ChildProcess child({"/nonexistent/flip_nothing"});
  const auto status = child.waitExit(10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 127);
}

TEST(ChildProcessTest, TerminateSendsSigtermAndRunsInItsOwnGroup) {
  ChildProcess child({"/bin/sleep", "30"});
  ASSERT_TRUE(child.started());
  EXPECT_EQ(getpgid(child.pid()), child.pid());
  EXPECT_FALSE(child.waitExit(50ms));
  EXPECT_TRUE(child.running());
  const auto status = child.terminate(5s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->signal, SIGTERM);
  EXPECT_EQ(status->describe(), "killed by signal 15");
  EXPECT_FALSE(child.running());
}

TEST(ChildProcessTest, KillEndsTheWholeGroupIncludingGrandchildren) {
  const flip_test::TempDir temp("child");
  const std::filesystem::path pid_file = temp / "grandchild.pid";
  pid_t grandchild = -1;
  {
    // The shell ignores SIGTERM, so only the group SIGKILL ends it and its sleeping child.
    ChildProcess child(
        {"/bin/sh", "-c", "trap '' TERM; sleep 60 & echo $! > " + pid_file.string() + "; wait"}, {},
        200ms);
    for (int i = 0; i < 500 && grandchild <= 0; ++i) {
      std::ifstream(pid_file) >> grandchild;
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_GT(grandchild, 0);
    EXPECT_TRUE(alive(grandchild));
  }  // destructor: SIGTERM (ignored), 200 ms, SIGKILL to the group
  // The grandchild is not ours to reap; wait until it is dead.
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    gone = !alive(grandchild);
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(gone);
}

}  // namespace
}  // namespace flip::testing
