// Loopback DDS tests of the typed endpoints: hostile trajectories are dropped and counted by
// reason (and logged at a limited rate), waits wake up, and many agents' instances are all kept.
#include <gtest/gtest.h>

#include <mutex>
#include <set>

#include "flip/transport/raw_trajectory.hpp"
#include "flip_test/dds_test_support.hpp"

namespace flip::transport {
namespace {

using testing::config;
using testing::make;
using testing::testDomain;
using testing::waitUntil;

RawTrajectory valid(uint32_t agent, uint32_t seq) {
  RawTrajectory t;
  t.agent_id = agent;
  t.seq = seq;
  t.stamp = 1.0;
  t.start_time = 1.2;
  t.durations = {0.5, 0.5};
  t.coefficients.assign(36, 0.25);
  return t;
}

uint64_t total(const protocol::RejectionCounts& c) {
  return c.accepted + c.rejected() + c.repeats();
}

class HostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const uint32_t d = testDomain(5);
    agent_ = make(config(d, 0, 3, 1));     // agent 0: a known sender
    outsider_ = make(config(d, 1, 3, 1));  // the world's index: not an agent
    ParticipantConfig rc = config(d, 2, 3, 1);
    rc.log = [this](std::string_view line) {
      std::lock_guard<std::mutex> lock(log_mutex_);
      log_.emplace_back(line);
    };
    receiver_ = make(rc);
    ASSERT_TRUE(agent_ && outsider_ && receiver_);
    agent_writer_ = std::move(agent_->createWriter<RawTrajectory>()).value();
    outsider_writer_ = std::move(outsider_->createWriter<RawTrajectory>()).value();
    reader_ = std::move(receiver_->createReader<protocol::AgentTrajectory>()).value();
    reader_->setSimTime(1.0);
    ASSERT_TRUE(waitUntil([&] {
      return reader_->matchedWriters() == 2 && agent_writer_->matchedReaders() == 1 &&
             outsider_writer_->matchedReaders() == 1;
    }));
  }

  // Publishes until the reader has counted one more sample (best effort may lose one), then
  // returns the counts' change. `bump` refreshes the sample between attempts.
  protocol::RejectionCounts send(Writer<RawTrajectory>& writer, RawTrajectory t,
                                 bool bump_seq = true) {
    const protocol::RejectionCounts before = reader_->counts();
    for (int attempt = 0; attempt < 20; ++attempt) {
      EXPECT_TRUE(writer.publish(t).ok());
      if (waitUntil(
              [&] {
                reader_->take(accepted_);
                return total(reader_->counts()) > total(before);
              },
              std::chrono::milliseconds(500))) {
        break;
      }
      t.seq += bump_seq ? 1 : 0;
    }
    protocol::RejectionCounts delta = reader_->counts();
    delta.accepted -= before.accepted;
    for (size_t i = 0; i < protocol::kSampleCheckCount; ++i) {
      delta.by_reason[i] -= before.by_reason[i];
    }
    return delta;
  }

  std::unique_ptr<Participant> agent_;
  std::unique_ptr<Participant> outsider_;
  std::unique_ptr<Participant> receiver_;
  std::unique_ptr<Writer<RawTrajectory>> agent_writer_;
  std::unique_ptr<Writer<RawTrajectory>> outsider_writer_;
  std::unique_ptr<Reader<protocol::AgentTrajectory>> reader_;
  std::vector<protocol::AgentTrajectory> accepted_;
  std::mutex log_mutex_;
  std::vector<std::string> log_;
};

TEST_F(HostileTest, DropsEachKindOfBadTrajectoryAndCountsItByReason) {
  uint32_t seq = 10;
  EXPECT_EQ(send(*agent_writer_, valid(0, seq)).accepted, 1u);

  struct Case {
    const char* name;
    RawTrajectory sample;
    protocol::SampleCheck expected;
  };
  std::vector<Case> cases;
  RawTrajectory t = valid(0, 0);
  t.coefficients[5] = std::nan("");
  cases.push_back({"NaN coefficient", t, protocol::SampleCheck::kNonFinite});
  t = valid(0, 0);
  t.coefficients.pop_back();
  cases.push_back({"wrong size", t, protocol::SampleCheck::kBadSize});
  t = valid(0, 0);
  t.durations[1] = -0.5;
  cases.push_back({"negative duration", t, protocol::SampleCheck::kBadDuration});
  t = valid(0, 0);
  t.start_time = 1e12;
  cases.push_back({"absurd start time", t, protocol::SampleCheck::kBadTime});
  t = valid(5, 0);
  cases.push_back({"key is not the sender", t, protocol::SampleCheck::kKeyMismatch});
  for (Case& c : cases) {
    c.sample.seq = ++seq;
    const protocol::RejectionCounts delta = send(*agent_writer_, c.sample);
    EXPECT_EQ(delta.accepted, 0u) << c.name;
    EXPECT_EQ(delta.of(c.expected), 1u) << c.name << ": " << toString(c.expected);
  }
  // Beyond the IDL's 64 pieces, Fast DDS refuses to serialize: the sample never leaves.
  t = valid(0, ++seq);
  t.durations.assign(65, 0.1);
  t.coefficients.assign(65 * 18, 0.0);
  EXPECT_FALSE(agent_writer_->publish(t).ok());
  EXPECT_EQ(send(*agent_writer_, valid(0, 9), false).of(protocol::SampleCheck::kStaleSequence), 1u);
  // The last accepted sequence again: a deliberate repeat, dropped quietly and not a rejection.
  EXPECT_EQ(send(*agent_writer_, valid(0, 10), false).repeats(), 1u);
  EXPECT_EQ(send(*outsider_writer_, valid(1, 50)).of(protocol::SampleCheck::kUnauthorized), 1u);
  EXPECT_EQ(send(*agent_writer_, valid(0, ++seq)).accepted, 1u);  // still alive and accepting

  ASSERT_EQ(accepted_.size(), 2u);
  for (const protocol::AgentTrajectory& a : accepted_) {
    EXPECT_EQ(a.trajectory.check(), planning::TrajectoryCheck::kOk);
  }
  const protocol::RejectionCounts all = receiver_->rejections();
  EXPECT_EQ(all.rejected(), cases.size() + 2);
  EXPECT_EQ(receiver_->networkStats().samples_rejected, cases.size() + 2);
}

TEST_F(HostileTest, LogsTheFirstDropsAndThenOnlySummaries) {
  RawTrajectory bad = valid(0, 1);
  bad.coefficients[0] = std::numeric_limits<double>::infinity();
  for (uint32_t i = 0; i < 30; ++i) {
    bad.seq = 100 + i;
    send(*agent_writer_, bad);
  }
  EXPECT_EQ(reader_->counts().of(protocol::SampleCheck::kNonFinite), 30u);
  std::lock_guard<std::mutex> lock(log_mutex_);
  EXPECT_GE(log_.size(), 5u);
  EXPECT_LE(log_.size(), 7u);  // 5 verbatim lines plus at most a summary or two
  EXPECT_NE(log_[0].find("non_finite"), std::string::npos) << log_[0];
  EXPECT_NE(log_[0].find("from participant 0"), std::string::npos) << log_[0];
}

// A participant claiming agent 0's index (flip_hostile --impersonate) while agent 0 publishes: its
// trajectories are dropped as contested, whatever their sequence numbers, and the real agent's
// keep arriving (a receiver keyed only by agent id would interleave both, or lock the real one
// out behind the impostor's higher numbers).
TEST(SourceArbiterDdsTest, AnImpostorOfAFlyingAgentIsContestedAndTheAgentKeepsItsTrack) {
  const uint32_t d = testDomain(6);
  auto agent = make(config(d, 0, 3, 1));
  auto receiver = make(config(d, 1, 3, 1));
  auto impostor_or = Participant::createClaiming(config(d, 2, 3, 1), 0);
  ASSERT_TRUE(impostor_or.ok()) << impostor_or.error().message;
  auto impostor = std::move(*impostor_or);
  ASSERT_TRUE(agent && receiver && impostor);
  auto real_writer = std::move(agent->createWriter<RawTrajectory>()).value();
  auto fake_writer = std::move(impostor->createWriter<RawTrajectory>()).value();
  auto reader = std::move(receiver->createReader<protocol::AgentTrajectory>()).value();
  reader->setSimTime(1.0);
  ASSERT_TRUE(waitUntil([&] { return reader->matchedWriters() == 2; }));
  std::vector<protocol::AgentTrajectory> got;
  uint32_t seq = 1;
  ASSERT_TRUE(waitUntil([&] {  // the real agent is heard first
    EXPECT_TRUE(real_writer->publish(valid(0, seq++)).ok());
    reader->take(got);
    return !got.empty();
  }));
  ASSERT_TRUE(waitUntil([&] {
    EXPECT_TRUE(fake_writer->publish(valid(0, 1000 + seq)).ok());
    EXPECT_TRUE(real_writer->publish(valid(0, seq++)).ok());
    reader->take(got);
    return reader->counts().of(protocol::SampleCheck::kContested) >= 3;
  }));
  for (const protocol::AgentTrajectory& t : got) {
    EXPECT_LT(t.seq, 1000u) << "an impostor's sample was accepted";
  }
  const size_t before = got.size();
  ASSERT_TRUE(waitUntil([&] {
    EXPECT_TRUE(real_writer->publish(valid(0, seq++)).ok());
    reader->take(got);
    return got.size() > before;
  }));
  EXPECT_EQ(receiver->rejections().of(protocol::SampleCheck::kContested),
            reader->counts().of(protocol::SampleCheck::kContested));
}

TEST(EndpointWaitTest, WaitReportsTimeoutDataAndWake) {
  const uint32_t d = testDomain(9);
  auto a = make(config(d, 0, 2, 0));
  auto b = make(config(d, 1, 2, 0));
  ASSERT_TRUE(a && b);
  auto writer = std::move(a->createWriter<protocol::Event>()).value();
  auto reader = std::move(b->createReader<protocol::Event>()).value();
  ASSERT_TRUE(
      waitUntil([&] { return writer->matchedReaders() == 1 && reader->matchedWriters() == 1; }));
  EXPECT_EQ(reader->wait(std::chrono::milliseconds(50)), WaitResult::kTimeout);
  EXPECT_EQ(b->waitForData(std::chrono::milliseconds(50)), WaitResult::kTimeout);
  protocol::Event e;
  e.kind = protocol::EventKind::kAgentUp;
  ASSERT_TRUE(writer->publish(e).ok());
  EXPECT_EQ(reader->wait(std::chrono::seconds(5)), WaitResult::kData);
  EXPECT_EQ(b->waitForData(std::chrono::seconds(5)), WaitResult::kData);
  std::vector<protocol::Event> got;
  EXPECT_EQ(reader->take(got), 1u);
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    b->wake();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(reader->wait(std::chrono::seconds(10)), WaitResult::kWoken);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  waker.join();
}

TEST(EndpointScaleTest, KeepsOneInstancePerAgentForMoreThanTenAgents) {
  const uint32_t d = testDomain(13);
  constexpr uint32_t kAgents = 12;  // Fast DDS's default resource limit is 10 instances
  std::vector<std::unique_ptr<Participant>> agents;
  std::vector<std::unique_ptr<Writer<RawTrajectory>>> writers;
  for (uint32_t i = 0; i < kAgents; ++i) {
    agents.push_back(make(config(d, i, kAgents + 1, kAgents)));
    ASSERT_TRUE(agents.back());
    writers.push_back(std::move(agents.back()->createWriter<RawTrajectory>()).value());
  }
  auto recorder = make(config(d, kAgents, kAgents + 1, kAgents));
  ASSERT_TRUE(recorder);
  auto reader = std::move(recorder->createReader<protocol::AgentTrajectory>()).value();
  ASSERT_TRUE(
      waitUntil([&] { return reader->matchedWriters() == kAgents; }, std::chrono::seconds(20)));
  std::set<uint32_t> seen;
  std::vector<protocol::AgentTrajectory> got;
  for (uint32_t round = 1; round < 50 && seen.size() < kAgents; ++round) {
    for (uint32_t i = 0; i < kAgents; ++i) {
      ASSERT_TRUE(writers[i]->publish(valid(i, round)).ok());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    got.clear();
    reader->take(got);
    for (const protocol::AgentTrajectory& t : got) {
      seen.insert(t.agent_id);
    }
  }
  EXPECT_EQ(seen.size(), kAgents);
  EXPECT_EQ(reader->counts().rejected(), 0u);
}

}  // namespace
}  // namespace flip::transport
