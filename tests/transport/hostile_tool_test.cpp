// Runs the real flip_hostile process against a receiving participant: every hostile kind is
// dropped and counted by its reason, garbage datagrams crash nothing, legit samples still pass.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <string>

#include "dds_test_support.hpp"
#include "flip/transport/raw_trajectory.hpp"

extern char** environ;

namespace flip::transport {
namespace {

using testing::config;
using testing::make;
using testing::testDomain;

struct Child {
  pid_t pid = -1;
  int out = -1;
};

Child spawn(const std::vector<std::string>& args) {
  int pipe_fds[2];
  EXPECT_EQ(pipe(pipe_fds), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  std::vector<char*> argv;
  for (const std::string& a : args) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  Child child;
  EXPECT_EQ(posix_spawn(&child.pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  child.out = pipe_fds[0];
  return child;
}

std::string readAll(int fd) {
  std::string text;
  char buffer[512];
  ssize_t n = 0;
  while ((n = read(fd, buffer, sizeof(buffer))) > 0) {
    text.append(buffer, static_cast<size_t>(n));
  }
  close(fd);
  return text;
}

TEST(HostileToolTest, EveryHostileKindIsDroppedAndCountedAndNothingCrashes) {
  const uint32_t d = testDomain(41);
  // Run layout: agents 0 and 1, the receiver (world) 2, flip_hostile 3 and 4.
  auto agent = make(config(d, 0, 5, 2));
  auto receiver = make(config(d, 2, 5, 2));
  ASSERT_TRUE(agent && receiver);
  auto legit = std::move(agent->createWriter<RawTrajectory>()).value();
  auto reader = std::move(receiver->createReader<AgentTrajectory>()).value();
  reader->setSimTime(0.0);

  Child child =
      spawn({FLIP_HOSTILE_EXE, "--domain", std::to_string(d), "--index", "3", "--count", "5",
             "--agents", "2", "--impersonate", "1", "--rate", "100", "--duration", "2"});
  std::vector<AgentTrajectory> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int status = 0;
  pid_t done = 0;
  while (done == 0 && std::chrono::steady_clock::now() < end) {
    reader->wait(std::chrono::milliseconds(20));
    reader->take(got);
    done = waitpid(child.pid, &status, WNOHANG);
  }
  ASSERT_EQ(done, child.pid) << "flip_hostile did not finish";
  const std::string report = readAll(child.out);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << report;
  EXPECT_NE(report.find("\"garbage\""), std::string::npos) << report;
  reader->take(got);

  const RejectionCounts c = reader->counts();
  for (SampleCheck reason :
       {SampleCheck::kNonFinite, SampleCheck::kBadSize, SampleCheck::kBadDuration,
        SampleCheck::kBadTime, SampleCheck::kOversized, SampleCheck::kKeyMismatch,
        SampleCheck::kStaleSequence, SampleCheck::kUnknownSender}) {
    EXPECT_GE(c.of(reason), 5u) << toString(reason);
  }
  EXPECT_EQ(c.accepted, 1u);  // only the parked sample that "stale" is older than
  ASSERT_EQ(got.size(), 1u);
  // The accepted sample is the parked one (10 km away) or, when that best-effort sample went out
  // before this reader had matched (seen on a loaded machine), the first "stale" one (seq 1), which
  // nothing newer precedes then. Either way every malformed kind was dropped (counts above).
  const bool parked = got[0].trajectory.positionAt(0.5).x() > 1e3;
  EXPECT_TRUE(parked || got[0].seq == 1) << "accepted seq " << got[0].seq;

  // The receiver still works after the garbage datagrams.
  RawTrajectory t;
  t.agent_id = 0;
  t.seq = 1;
  t.start_time = 0.5;
  t.durations = {1.0};
  t.coefficients.assign(18, 0.0);
  got.clear();
  ASSERT_TRUE(testing::waitUntil([&] {
    EXPECT_TRUE(legit->publish(t).ok());
    ++t.seq;
    reader->take(got);
    return !got.empty();
  }));
  EXPECT_EQ(got[0].agent_id, 0u);
}

}  // namespace
}  // namespace flip::transport
