// Secured Fast DDS participants on loopback, made from a run's real PKI: PKI-DH gives each the
// identity tag of its certificate, permissions decide which writers exist, authenticated peers
// exchange samples and know each other by identity, and neither a plain participant nor one
// whose certificate comes from another CA reads a single sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "flip/participant_setup/participant_setup.hpp"
#include "flip/security/identity_tag.hpp"
#include "flip/security/run_pki.hpp"
#include "flip/transport/raw_trajectory.hpp"
#include "flip_test/dds_test_support.hpp"
#include "flip_test/temp_dir.hpp"

namespace flip::transport {
namespace {

using testing::config;
using testing::make;
using testing::testDomain;

constexpr uint32_t kAgents = 2;
constexpr uint32_t kCount = kAgents + 2 + 1;  // agents, world, recorder, one tool (RunLayout)

// A run's PKI for `domain` in <temp>/<name>.
security::SecurityDir makePki(const flip_test::TempDir& temp, const std::string& name,
                              uint32_t domain) {
  security::SecurityDir dir(temp / name);
  const Status made =
      security::createRunPki(dir, participant_setup::runIdentities(kAgents), domain);
  EXPECT_TRUE(made) << made.error().message;
  return dir;
}

// Participant `index` of the run (count `count`) with identity `name` of `dir`.
ParticipantConfig secured(uint32_t domain, uint32_t index, uint32_t count,
                          const security::SecurityDir& dir, const std::string& name) {
  ParticipantConfig c = config(domain, index, count, kAgents);
  Result<SecurityConfig> security = participant_setup::securityConfigFor(dir, name, kAgents);
  EXPECT_TRUE(security) << security.error().message;
  if (security) c.security = std::move(*security);
  return c;
}

RawTrajectory trajectory(uint32_t agent, uint32_t seq) {
  RawTrajectory t;
  t.agent_id = agent;
  t.seq = seq;
  t.start_time = 0.5;
  t.durations = {1.0};
  t.coefficients.assign(18, 0.0);
  return t;
}

TEST(SecuredParticipantTest, PkiDhGivesThePrefixTheIdentityTagOfTheCertificate) {
  const uint32_t d = testDomain(71);
  const flip_test::TempDir temp("secured_prefix");
  const security::SecurityDir dir = makePki(temp, "security", d);
  auto agent = make(secured(d, 0, kCount, dir, "flip_agent_0"));
  ASSERT_TRUE(agent);
  const protocol::GuidPrefix prefix = agent->guidPrefix();
  EXPECT_TRUE(protocol::isAuthenticatedPrefix(prefix.data()));
  const auto tag = security::identityTagOfCertificate(dir.identity("flip_agent_0").certificate);
  ASSERT_TRUE(tag);
  EXPECT_TRUE(std::equal(tag->begin(), tag->end(), prefix.begin()));
  // A plain participant keeps the FLIP prefix.
  auto plain = make(config(d, 1, kCount, kAgents));
  ASSERT_TRUE(plain);
  EXPECT_FALSE(protocol::isAuthenticatedPrefix(plain->guidPrefix().data()));
}

TEST(SecuredParticipantTest, AnAgentIdentityMayPublishTrajectoriesButNotCommands) {
  const uint32_t d = testDomain(72);
  const flip_test::TempDir temp("secured_permissions");
  const security::SecurityDir dir = makePki(temp, "security", d);
  auto agent = make(secured(d, 0, kCount, dir, "flip_agent_0"));
  ASSERT_TRUE(agent);
  EXPECT_TRUE(agent->createWriter<protocol::AgentTrajectory>());
  EXPECT_TRUE(agent->createReader<protocol::Command>());
  const auto command_writer = agent->createWriter<protocol::Command>();
  EXPECT_FALSE(command_writer);  // create_datawriter fails per the permissions
  EXPECT_FALSE(agent->createWriter<protocol::ClockTick>());
  EXPECT_TRUE(agent->createReader<protocol::GroundTruth>());  // a restart reads its body once
  EXPECT_FALSE(agent->createWriter<protocol::Event>());       // not granted either
  // The world's identity may publish commands.
  auto world = make(secured(d, kAgents, kCount, dir, "flip_world"));
  ASSERT_TRUE(world);
  EXPECT_TRUE(world->createWriter<protocol::Command>());
}

TEST(SecuredParticipantTest, OnlyParticipantsOfTheRunsCaReadTrajectories) {
  const uint32_t d = testDomain(73);
  const flip_test::TempDir temp("secured_readers");
  const security::SecurityDir run = makePki(temp, "security", d);
  const security::SecurityDir other = makePki(temp, "other_ca", d);
  // One more slot than the run's layout for the intruders (their own ports).
  const uint32_t count = kCount + 2;
  auto agent = make(secured(d, 1, count, run, "flip_agent_1"));
  auto recorder = make(secured(d, kAgents + 1, count, run, "flip_recorder"));
  auto plain = make(config(d, kCount, count, kAgents));
  auto foreign = make(secured(d, kCount + 1, count, other, "flip_tool_0"));
  ASSERT_TRUE(agent && recorder && plain && foreign);
  auto writer = std::move(agent->createWriter<RawTrajectory>()).value();
  auto legit = std::move(recorder->createReader<protocol::AgentTrajectory>()).value();
  auto plain_reader = std::move(plain->createReader<protocol::AgentTrajectory>()).value();
  auto foreign_reader = std::move(foreign->createReader<protocol::AgentTrajectory>()).value();
  legit->setSimTime(0.0);
  plain_reader->setSimTime(0.0);
  foreign_reader->setSimTime(0.0);

  std::vector<protocol::AgentTrajectory> got;
  std::vector<protocol::ReceiveInfo> infos;
  std::vector<protocol::AgentTrajectory> intruded;
  uint32_t seq = 1;
  // The secured pair matches within seconds (handshakes resend after 0.5 s, 1 s, ...).
  ASSERT_TRUE(testing::waitUntil(
      [&] {
        EXPECT_TRUE(writer->publish(trajectory(1, seq++)).ok());
        legit->take(got, &infos);
        plain_reader->take(intruded);
        foreign_reader->take(intruded);
        return got.size() >= 5;
      },
      std::chrono::seconds(30)));
  ASSERT_FALSE(infos.empty());
  EXPECT_EQ(infos.front().sender.index, 1u);  // known by its certificate, not by a claim
  EXPECT_EQ(got.front().agent_id, 1u);
  // Keep publishing for 3 more seconds: the intruders had every chance to match.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < end) {
    EXPECT_TRUE(writer->publish(trajectory(1, seq++)).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    plain_reader->take(intruded);
    foreign_reader->take(intruded);
  }
  EXPECT_TRUE(intruded.empty());
  EXPECT_EQ(plain_reader->counts().accepted, 0u);
  EXPECT_EQ(foreign_reader->counts().accepted, 0u);
  // Discovery counts only authenticated peers: the foreign participant claims the subject of the
  // run's flip_tool_0 (index 4) in plain SPDP, yet the recorder knows only the agent.
  EXPECT_EQ(recorder->discoveredIndices(), std::vector<uint32_t>{1});
  EXPECT_TRUE(foreign->discoveredIndices().empty());
}

}  // namespace
}  // namespace flip::transport
