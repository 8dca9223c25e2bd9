// Collision bookkeeping: one start and one end event per contact, deepest penetration, close-all.
#include "flip/sim_world/collision_tracker.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <map>
#include <random>
#include <set>

namespace flip::sim_world {
namespace {

Contact obstacle(uint32_t agent, double depth) {
  return {protocol::EventKind::kCollisionObstacle, agent, protocol::kNoAgent,
          Eigen::Vector3d(agent, 0, 0), depth};
}

Contact pair(uint32_t a, uint32_t b, double depth) {
  return {protocol::EventKind::kCollisionAgent, a, b, Eigen::Vector3d(a, b, 0), depth};
}

TEST(CollisionTrackerTest, AContactGivesAStartEventAndAnEndEventWithTheDeepestPenetration) {
  CollisionTracker tracker;
  std::vector<protocol::Event> events;
  tracker.update(0.0, {}, events);
  tracker.update(0.02, {obstacle(3, 0.01)}, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kCollisionObstacle);
  EXPECT_EQ(events[0].sim_time, 0.02);
  EXPECT_EQ(events[0].end_time, 0.02);
  EXPECT_EQ(events[0].other_id, protocol::kNoAgent);
  EXPECT_EQ(events[0].detail, "start");
  EXPECT_TRUE(tracker.colliding(3));
  tracker.update(0.04, {obstacle(3, 0.05)}, events);
  tracker.update(0.06, {obstacle(3, 0.02)}, events);
  EXPECT_EQ(events.size(), 1u);
  tracker.update(0.08, {}, events);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].sim_time, 0.02);
  EXPECT_EQ(events[1].end_time, 0.08);
  EXPECT_EQ(events[1].value, 0.05);
  EXPECT_EQ(events[1].detail, "end");
  EXPECT_FALSE(tracker.colliding(3));
  EXPECT_EQ(tracker.counts().obstacle, 1u);
}

TEST(CollisionTrackerTest, EveryContactStartsAndEndsOnceWhateverTheSequence) {
  std::mt19937_64 rng = flip_test::seededRng(21);
  std::bernoulli_distribution on(0.3);
  CollisionTracker tracker;
  std::vector<protocol::Event> events;
  std::set<std::pair<uint32_t, uint32_t>> previous;
  int rising = 0;
  for (int tick = 0; tick < 300; ++tick) {
    std::vector<Contact> contacts;
    std::set<std::pair<uint32_t, uint32_t>> now;
    for (uint32_t a = 0; a < 4; ++a) {
      if (on(rng)) {
        contacts.push_back(obstacle(a, 0.01));
        now.insert({a, protocol::kNoAgent});
      }
      for (uint32_t b = a + 1; b < 4; ++b) {
        if (on(rng)) {
          contacts.push_back(pair(a, b, 0.02));
          now.insert({a, b});
        }
      }
    }
    for (const auto& key : now) {
      rising += previous.count(key) == 0 ? 1 : 0;
    }
    tracker.update(0.02 * tick, contacts, events);
    for (uint32_t a = 0; a < 4; ++a) {
      bool in = false;
      for (const auto& key : now) {
        in = in || key.first == a || key.second == a;
      }
      EXPECT_EQ(tracker.colliding(a), in);
    }
    previous = now;
  }
  tracker.closeAll(6.0, events);
  std::map<std::tuple<int, uint32_t, uint32_t, double>, int> balance;
  int starts = 0;
  for (const protocol::Event& e : events) {
    const bool end = e.detail == "end";
    starts += end ? 0 : 1;
    EXPECT_EQ(end, e.end_time > e.sim_time);
    balance[{static_cast<int>(e.kind), e.agent_id, e.other_id, e.sim_time}] += end ? -1 : 1;
  }
  EXPECT_EQ(starts, rising);
  EXPECT_EQ(tracker.counts().obstacle + tracker.counts().agent, static_cast<uint64_t>(rising));
  for (const auto& [key, b] : balance) {
    EXPECT_EQ(b, 0);
  }
  EXPECT_EQ(tracker.open(), 0u);
}

TEST(CollisionTrackerTest, CloseAllEndsOpenContactsAfterTheirStart) {
  CollisionTracker tracker;
  std::vector<protocol::Event> events;
  tracker.update(1.0, {pair(1, 2, 0.1), obstacle(0, 0.2)}, events);
  ASSERT_EQ(events.size(), 2u);
  tracker.closeAll(1.02, events);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[2].end_time, 1.02);
  EXPECT_EQ(events[3].end_time, 1.02);
  EXPECT_EQ(tracker.open(), 0u);
  EXPECT_FALSE(tracker.colliding(1));
}

}  // namespace
}  // namespace flip::sim_world
