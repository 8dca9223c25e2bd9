// world_state.json: a checkpoint reads back as it was written (trajectories to the last bit),
// names the field of a damaged one, and gives the tick a restarted world goes on at.
#include "flip/sim_world/world_checkpoint.hpp"

#include "world_test_support.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

namespace flip::sim_world {
namespace {

WorldCheckpoint sampleCheckpoint() {
  std::mt19937_64 rng = flip_test::seededRng(12);
  WorldCheckpoint c;
  c.sim.tick = 412;
  c.sim_time = 8.24;
  c.wall_s = 12345.678;
  c.real_time_factor = 0.5;
  c.event_seq = 17;
  c.command_seq = 4;
  c.clock_tick = 913;
  for (int i = 0; i < 3; ++i) {
    AgentTrack t;
    t.start = Eigen::Vector3d(i, 0.5, 2);
    t.current = testing::randomTrajectory(rng, Eigen::Vector3d(i, 0, 2), 7.0, 4);
    if (i == 1) t.pending = testing::randomTrajectory(rng, Eigen::Vector3d(i, 1, 2), 8.5, 3);
    t.heard = true;
    t.seq = 30u + static_cast<uint32_t>(i);
    t.source = 0xabcdef01u;
    t.stamp = 7.9;
    t.status = 3;
    t.neighbours = 2;
    t.last_heard_s = 8.1;
    t.liveness = i == 2 ? Liveness::kDown : Liveness::kUp;
    t.crashed = i == 2;
    t.absent = i == 0;
    t.dead_source = i == 0 ? std::optional<uint32_t>(77u) : std::nullopt;
    t.hold = Eigen::Vector3d(1.0 / 3.0, 2, 3);
    c.sim.tracks.push_back(t);
  }
  c.sim.open_contacts.push_back(
      {protocol::EventKind::kCollisionAgent, 0, 1, 8.0, 0.012, Eigen::Vector3d(1, 2, 3)});
  c.sim.collision_counts = {2, 1};
  return c;
}

TEST(WorldCheckpointTest, ReadsBackWhatItWrote) {
  const WorldCheckpoint c = sampleCheckpoint();
  const Result<WorldCheckpoint> back = checkpointFromJson(toJson(c), 3, "world_state.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->sim.tick, 412u);
  EXPECT_EQ(back->sim_time, 8.24);
  EXPECT_EQ(back->wall_s, 12345.678);
  EXPECT_EQ(back->event_seq, 17u);
  EXPECT_EQ(back->command_seq, 4u);
  EXPECT_EQ(back->clock_tick, 913u);
  ASSERT_EQ(back->sim.tracks.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const AgentTrack& a = c.sim.tracks[i];
    const AgentTrack& b = back->sim.tracks[i];
    EXPECT_EQ(b.current.startTime(), a.current.startTime());
    EXPECT_EQ(b.current.durations(), a.current.durations());
    EXPECT_EQ(b.current.coeffs(), a.current.coeffs());
    EXPECT_EQ(b.pending.empty(), a.pending.empty());
    if (!a.pending.empty()) {
      EXPECT_EQ(b.pending.coeffs(), a.pending.coeffs());
    }
    EXPECT_EQ(b.seq, a.seq);
    EXPECT_EQ(b.source, a.source);
    EXPECT_EQ(b.liveness, a.liveness);
    EXPECT_EQ(b.crashed, a.crashed);
    EXPECT_EQ(b.absent, a.absent);
    EXPECT_EQ(b.dead_source, a.dead_source);
    EXPECT_EQ(b.hold, a.hold);
    EXPECT_EQ(b.start, a.start);
  }
  ASSERT_EQ(back->sim.open_contacts.size(), 1u);
  EXPECT_EQ(back->sim.open_contacts[0].kind, protocol::EventKind::kCollisionAgent);
  EXPECT_EQ(back->sim.open_contacts[0].other, 1u);
  EXPECT_EQ(back->sim.open_contacts[0].deepest_m, 0.012);
  EXPECT_EQ(back->sim.collision_counts.obstacle, 2u);
  EXPECT_EQ(back->sim.collision_counts.agent, 1u);
}

TEST(WorldCheckpointTest, NamesTheFieldOfADamagedCheckpoint) {
  const std::string text = toJson(sampleCheckpoint());
  const auto other_count = checkpointFromJson(text, 5, "world_state.json");
  ASSERT_FALSE(other_count.ok());
  EXPECT_EQ(other_count.error().message,
            "world_state.json.tracks: expected one track per agent (5)");
  std::string broken = text;
  broken.replace(broken.find("\"coeffs\":[") + 10, 0, "\"x\",");
  const auto bad_coeffs = checkpointFromJson(broken, 3, "world_state.json");
  ASSERT_FALSE(bad_coeffs.ok());
  EXPECT_EQ(bad_coeffs.error().message.rfind("world_state.json.tracks[0].current", 0), 0u)
      << bad_coeffs.error().message;
  const auto cut = checkpointFromJson(text.substr(0, text.size() / 2), 3, "world_state.json");
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().message, "world_state.json: expected an object");
}

TEST(WorldCheckpointTest, ResumesAtTheTimeTheSwarmFlewOnMeanwhile) {
  WorldCheckpoint c = sampleCheckpoint();                 // tick 412 at 8.24 s, half real time
  EXPECT_EQ(resumeTick(c, c.wall_s + 4.0, 50.0), 512u);   // 8.24 + 2.0 s
  EXPECT_EQ(resumeTick(c, c.wall_s + 4.01, 50.0), 513u);  // rounded up to a tick
  EXPECT_EQ(resumeTick(c, c.wall_s - 1.0, 50.0), 413u);   // never the checkpoint's tick again
}

}  // namespace
}  // namespace flip::sim_world
