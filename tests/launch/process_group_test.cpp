// ProcessGroup with /bin/sh children: how endings are classified, logs, group membership, and a
// final kill that also finds descendants which left the group.
#include "flip/launch/process_group.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

namespace flip::launch {
namespace {

bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && line[close + 2] != 'Z';
}

class ProcessGroupTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(group_.open().ok()); }
  void TearDown() override { group_.killAll(5.0); }
  std::size_t sh(const std::string& name, const std::string& script) {
    const auto index = group_.spawn({name, "/bin/sh", {"-c", script}, dir_ / (name + ".log")});
    EXPECT_TRUE(index.ok()) << index.error().message;
    return index.ok() ? *index : 0;
  }
  void reapUntil(const std::vector<std::size_t>& indices, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (;;) {
      group_.reap();
      bool done = true;
      for (std::size_t i : indices) done = done && !group_.running(i);
      if (done || std::chrono::steady_clock::now() > until) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // Waits up to 5 s for `path` to hold at least `bytes` bytes (children write asynchronously).
  static void waitForSize(const std::filesystem::path& path, std::uintmax_t bytes) {
    for (int i = 0; i < 500; ++i) {
      std::error_code ec;
      if (std::filesystem::file_size(path, ec) >= bytes && !ec) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  flip_test::TempDir temp_{"group"};
  const std::filesystem::path dir_ = temp_.path();
  ProcessGroup group_;
};

TEST_F(ProcessGroupTest, ClassifiesHowChildrenEnd) {
  const auto ok = sh("ok", "exit 0");
  const auto failed = sh("failed", "exit 3");
  const auto segv = sh("segv", "kill -SEGV $$");
  const auto sleeper = sh("sleeper", "exec sleep 30");
  const auto stubborn = sh("stubborn", "trap '' TERM; echo ready; sleep 30");
  reapUntil({ok, failed, segv}, 5.0);
  waitForSize(dir_ / "stubborn.log", 1);  // the trap is set once it echoes
  group_.terminate(sleeper);
  group_.terminate(stubborn);
  reapUntil({sleeper}, 5.0);
  EXPECT_TRUE(group_.running(stubborn));
  EXPECT_TRUE(group_.killAll(5.0));
  const auto& r = group_.records();
  EXPECT_EQ(r[ok].state, ProcessState::kExited);
  EXPECT_EQ(r[failed].state, ProcessState::kCrashed);
  EXPECT_EQ(r[failed].exit_code, 3);
  EXPECT_EQ(r[segv].state, ProcessState::kCrashed);
  EXPECT_EQ(r[segv].signal, SIGSEGV);
  EXPECT_EQ(r[sleeper].state, ProcessState::kStopped);
  EXPECT_EQ(r[stubborn].state, ProcessState::kKilled);
  EXPECT_FALSE(isFailure(r[sleeper].state));
  EXPECT_TRUE(isFailure(r[stubborn].state));
}

TEST_F(ProcessGroupTest, WritesOutputToTheLogAndJoinsTheGroup) {
  const auto child = sh("talker", "echo out; echo err >&2; sleep 30");
  EXPECT_EQ(getpgid(group_.records()[child].pid), group_.pgid());
  EXPECT_NE(group_.pgid(), getpgrp());
  waitForSize(dir_ / "talker.log", 8);
  std::ifstream log(dir_ / "talker.log");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_EQ(text.str(), "out\nerr\n");
}

// The nice value of a running process (field 19 of /proc/PID/stat).
int niceOf(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  std::istringstream fields(line.substr(line.rfind(')') + 2));
  std::string field;
  for (int i = 3; i <= 19; ++i) fields >> field;
  return std::stoi(field);
}

TEST_F(ProcessGroupTest, StartsAChildNiceLevelsBelowItsLauncher) {
  ChildSpec spec{"nicer", "/bin/sh", {"-c", "exec sleep 30"}, dir_ / "nicer.log"};
  spec.nice_increment = 7;
  const auto nicer = group_.spawn(spec);
  ASSERT_TRUE(nicer.ok()) << nicer.error().message;
  const auto plain = sh("plain", "exec sleep 30");
  const int own = niceOf(getpid());
  EXPECT_EQ(niceOf(group_.records()[*nicer].pid), std::min(19, own + 7));
  EXPECT_EQ(niceOf(group_.records()[plain].pid), own);
}

TEST_F(ProcessGroupTest, KillAllFindsDescendantsThatLeftTheGroup) {
  const std::string pid_file = (dir_ / "escaped.pid").string();
  sh("parent", "setsid sleep 30 & echo $! > " + pid_file + "; sleep 30 & wait");
  waitForSize(pid_file, 2);
  std::ifstream in(pid_file);
  pid_t escaped = -1;
  in >> escaped;
  ASSERT_GT(escaped, 0);
  ASSERT_TRUE(alive(escaped));
  for (int i = 0; i < 500 && getpgid(escaped) == group_.pgid(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // until setsid() has run
  }
  ASSERT_NE(getpgid(escaped), group_.pgid());
  EXPECT_TRUE(group_.killAll(5.0));
  EXPECT_FALSE(alive(escaped));
  EXPECT_FALSE(group_.anyRunning());
}

TEST_F(ProcessGroupTest, ReportsABinaryThatCannotStart) {
  const auto spawned = group_.spawn({"ghost", dir_ / "no-such-binary", {}, dir_ / "ghost.log"});
  ASSERT_FALSE(spawned.ok());
  EXPECT_NE(spawned.error().message.find("cannot start"), std::string::npos);
  EXPECT_TRUE(group_.records().empty());
}

TEST_F(ProcessGroupTest, SpawnAllKeepsTheChildrenThatStarted) {
  const Status started = group_.spawnAll({{"a", "/bin/sleep", {"30"}, dir_ / "a.log"},
                                          {"ghost", dir_ / "no-such-binary", {}, dir_ / "g.log"},
                                          {"b", "/bin/sleep", {"30"}, dir_ / "b.log"}});
  ASSERT_FALSE(started.ok());
  EXPECT_NE(started.error().message.find("no-such-binary"), std::string::npos);
  ASSERT_EQ(group_.records().size(), 2u);
  EXPECT_EQ(group_.records()[0].spec.name, "a");
  EXPECT_EQ(group_.records()[1].spec.name, "b");
  EXPECT_TRUE(group_.anyRunning());
  EXPECT_TRUE(group_.killAll(5.0));
  EXPECT_FALSE(alive(group_.records()[0].pid) || alive(group_.records()[1].pid));
}

}  // namespace
}  // namespace flip::launch
