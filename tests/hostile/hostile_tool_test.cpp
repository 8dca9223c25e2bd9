// Runs the real flip_hostile process against a receiving participant: every hostile kind is
// dropped and counted by its reason, garbage datagrams crash nothing, legit samples still pass.
#include <gtest/gtest.h>

#include <unistd.h>
#include "flip_test/temp_dir.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "flip/transport/raw_trajectory.hpp"
#include "flip_test/child_process.hpp"
#include "flip_test/dds_test_support.hpp"

namespace flip::transport {
namespace {

using testing::config;
using testing::make;
using testing::testDomain;

using flip::testing::ChildProcess;

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(HostileToolTest, EveryHostileKindIsDroppedAndCountedAndNothingCrashes) {
  const uint32_t d = testDomain(41);
  // Run layout: agents 0 and 1, the receiver (world) 2, flip_hostile 3 and 4.
  auto agent = make(config(d, 0, 5, 2));
  auto receiver = make(config(d, 2, 5, 2));
  ASSERT_TRUE(agent && receiver);
  auto legit = std::move(agent->createWriter<RawTrajectory>()).value();
  auto reader = std::move(receiver->createReader<protocol::AgentTrajectory>()).value();
  reader->setSimTime(0.0);

  const flip_test::TempDir temp("hostile");
  const std::filesystem::path log = temp / "hostile.log";
  ChildProcess child(
      {FLIP_HOSTILE_EXE, "--domain", std::to_string(d), "--index", "3", "--count", "5", "--agents",
       "2", "--impersonate", "1", "--rate", "100", "--duration", "2"},
      log);
  std::vector<protocol::AgentTrajectory> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::optional<flip::testing::ExitStatus> status;
  while (!status && std::chrono::steady_clock::now() < end) {
    reader->wait(std::chrono::milliseconds(20));
    reader->take(got);
    status = child.waitExit(std::chrono::milliseconds(0));
  }
  ASSERT_TRUE(status) << "flip_hostile did not finish";
  const std::string report = readFile(log);
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << report;
  EXPECT_NE(report.find("\"garbage\""), std::string::npos) << report;
  // Oversized trajectories (65 pieces and more) exceed the IDL's bound: the writer refuses them.
  EXPECT_EQ(report.find("\"refused_by_type\": 0,"), std::string::npos) << report;
  reader->take(got);

  const protocol::RejectionCounts c = reader->counts();
  for (protocol::SampleCheck reason :
       {protocol::SampleCheck::kNonFinite, protocol::SampleCheck::kBadSize,
        protocol::SampleCheck::kBadDuration, protocol::SampleCheck::kBadTime,
        protocol::SampleCheck::kKeyMismatch, protocol::SampleCheck::kUnauthorized}) {
    EXPECT_GE(c.of(reason), 5u) << toString(reason);
  }
  // "stale" repeats sequence 1: older than the parked sample (2), or, when that one was missed, a
  // repeat of the first "stale" sample taken.
  EXPECT_GE(c.of(protocol::SampleCheck::kStaleSequence) + c.repeats(), 5u);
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
