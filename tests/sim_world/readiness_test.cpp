// The start condition: every agent kReady with all neighbours, and the recorder matched.
#include "flip/sim_world/readiness.hpp"

#include "flip/protocol/agent_status.hpp"
#include "world_test_support.hpp"

#include <gtest/gtest.h>

namespace flip::sim_world {
namespace {

using testing::hover;
using testing::sample;

TEST(ReadinessTest, ReadyOnlyWhenEveryAgentIsReadyWithAllNeighboursAndTheRecorderMatched) {
  const int n = 4;
  AgentTracks tracks(std::vector<Eigen::Vector3d>(n, Eigen::Vector3d::Zero()), TrackParams{});
  const auto waiting = protocol::toCode(protocol::AgentStatus::kWaitingForMap);
  const auto ready = protocol::toCode(protocol::AgentStatus::kReady);
  EXPECT_FALSE(checkReady(tracks, true).ready);
  uint32_t seq = 0;
  for (uint32_t id = 0; id < n; ++id) {
    ASSERT_EQ(tracks.update(
                  sample(id, ++seq, 0.0, hover(Eigen::Vector3d::Zero(), 0, 10), waiting, 3), 0.0),
              TrackUpdate::kAccepted);
  }
  ReadyCheck c = checkReady(tracks, true);
  EXPECT_EQ(c.heard, 4u);
  EXPECT_EQ(c.ready_agents, 0u);
  EXPECT_FALSE(c.ready);
  for (uint32_t id = 0; id < n; ++id) {
    const uint32_t neighbours = id == 2 ? 2 : 3;  // agent 2 misses one neighbour
    ASSERT_EQ(
        tracks.update(
            sample(id, ++seq, 0.0, hover(Eigen::Vector3d::Zero(), 0, 10), ready, neighbours), 0.0),
        TrackUpdate::kAccepted);
  }
  c = checkReady(tracks, true);
  EXPECT_EQ(c.ready_agents, 3u);
  EXPECT_FALSE(c.ready);
  ASSERT_EQ(
      tracks.update(sample(2, ++seq, 0.0, hover(Eigen::Vector3d::Zero(), 0, 10), ready, 3), 0.0),
      TrackUpdate::kAccepted);
  EXPECT_TRUE(checkReady(tracks, true).ready);
  c = checkReady(tracks, false);
  EXPECT_FALSE(c.ready);
  EXPECT_EQ(c.summary(), "agents heard 4/4, ready 4/4, recorder not matched");
}

TEST(ReadinessTest, LateJoinersAreNeitherAwaitedNorCountedAsNeighbours) {
  AgentTracks tracks(std::vector<Eigen::Vector3d>(4, Eigen::Vector3d::Zero()), TrackParams{});
  tracks.markJoiningLate(3);
  const auto ready = protocol::toCode(protocol::AgentStatus::kReady);
  for (uint32_t id = 0; id < 3; ++id) {
    ASSERT_EQ(
        tracks.update(sample(id, 1, 0.0, hover(Eigen::Vector3d::Zero(), 0, 10), ready, 2), 0.0),
        TrackUpdate::kAccepted);
  }
  const ReadyCheck c = checkReady(tracks, true);
  EXPECT_TRUE(c.ready);
  EXPECT_EQ(c.agents, 3u);
  EXPECT_EQ(c.summary(), "agents heard 3/3, ready 3/3, recorder matched (1 join later)");
}

TEST(ReadinessTest, ASingleAgentNeedsNoNeighbours) {
  AgentTracks tracks({Eigen::Vector3d::Zero()}, TrackParams{});
  ASSERT_EQ(tracks.update(sample(0, 1, 0.0, hover(Eigen::Vector3d::Zero(), 0, 10),
                                 protocol::toCode(protocol::AgentStatus::kReady), 0),
                          0.0),
            TrackUpdate::kAccepted);
  EXPECT_TRUE(checkReady(tracks, true).ready);
}

}  // namespace
}  // namespace flip::sim_world
