// Tests of the FCL sphere checks against a known wall and of the agent-pair sweep.
#include "flip/world/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "flip/world/forest.hpp"
#include "flip_test/gradient_check.hpp"

namespace flip::world {
namespace {

// A 0.1 m thick wall of leaves at x in [2.0, 2.1], y and z in [-1, 1].
std::shared_ptr<const octomap::OcTree> wall() {
  ObstacleSet set;
  set.boxes.push_back(Aabb{Eigen::Vector3d(2.0, -1.0, -1.0), Eigen::Vector3d(2.1, 1.0, 1.0)});
  return rasterize(set, 0.1, Aabb{Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)});
}

TEST(CollisionTest, SphereAwayFromTheWallReportsItsClearance) {
  const CollisionWorld world(wall());
  ASSERT_TRUE(world.hasObstacles());
  for (const double x : {0.0, 1.5}) {
    const SphereClearance c = world.sphereClearance(Eigen::Vector3d(x, 0.0, 0.0), 0.2);
    EXPECT_FALSE(c.colliding);
    EXPECT_NEAR(c.clearance_m, 2.0 - x - 0.2, 1e-6);
    EXPECT_NEAR(c.obstacle_point.x(), 2.0, 1e-6);
    EXPECT_NEAR((c.sphere_point - Eigen::Vector3d(x + 0.2, 0.0, 0.0)).norm(), 0.0, 1e-6);
    EXPECT_FALSE(world.sphereCollides(Eigen::Vector3d(x, 0.0, 0.0), 0.2));
  }
}

TEST(CollisionTest, SphereAcrossTheWallEdgeMeasuresToTheCorner) {
  const CollisionWorld world(wall());
  const SphereClearance c = world.sphereClearance(Eigen::Vector3d(1.0, 2.0, 0.0), 0.1);
  EXPECT_NEAR(c.clearance_m, std::hypot(1.0, 1.0) - 0.1, 1e-6);
}

TEST(CollisionTest, SphereOverlappingTheWallCollides) {
  const CollisionWorld world(wall());
  for (const double x : {1.85, 2.05, 2.25}) {
    const SphereClearance c = world.sphereClearance(Eigen::Vector3d(x, 0.3, 0.0), 0.2);
    EXPECT_TRUE(c.colliding) << x;
    EXPECT_LE(c.clearance_m, 0.0);
    EXPECT_TRUE(world.sphereCollides(Eigen::Vector3d(x, 0.3, 0.0), 0.2));
  }
  EXPECT_FALSE(world.sphereCollides(Eigen::Vector3d(2.35, 0.3, 0.0), 0.2));
}

TEST(CollisionTest, ClearanceStopsAtTheCap) {
  const CollisionWorld world(wall());
  const Eigen::Vector3d centre(0.0, 0.0, 0.0);  // 1.8 m from the wall
  const SphereClearance capped = world.sphereClearance(centre, 0.2, 1.0);
  EXPECT_TRUE(capped.beyond_cap);
  EXPECT_FALSE(capped.colliding);
  EXPECT_DOUBLE_EQ(capped.clearance_m, 1.0);
  const SphereClearance found = world.sphereClearance(centre, 0.2, 3.0);
  EXPECT_FALSE(found.beyond_cap);
  EXPECT_NEAR(found.clearance_m, 1.8, 1e-6);
  EXPECT_TRUE(std::isnan(world.sphereClearance(centre, 0.2, 0.0).clearance_m));
}

TEST(CollisionTest, MapWithOnlyFreeLeavesHasNoObstacleInReach) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  tree->updateNode(octomap::point3d(1.0f, 0.0f, 0.0f), false);
  const CollisionWorld world(tree);
  const SphereClearance c = world.sphereClearance(Eigen::Vector3d::Zero(), 0.2);
  EXPECT_FALSE(c.colliding);
  EXPECT_TRUE(c.beyond_cap);
  EXPECT_TRUE(std::isinf(c.clearance_m));
}

TEST(CollisionTest, EmptyMapHasInfiniteClearance) {
  const CollisionWorld world(nullptr);
  EXPECT_FALSE(world.hasObstacles());
  EXPECT_TRUE(std::isinf(world.sphereClearance(Eigen::Vector3d::Zero(), 0.2).clearance_m));
  EXPECT_FALSE(world.sphereCollides(Eigen::Vector3d::Zero(), 0.2));
  const CollisionWorld empty_tree(std::make_shared<octomap::OcTree>(0.1));
  EXPECT_FALSE(empty_tree.hasObstacles());
}

TEST(CollisionTest, NonFiniteSphereIsNotChecked) {
  const CollisionWorld world(wall());
  EXPECT_TRUE(std::isnan(world.sphereClearance(Eigen::Vector3d(NAN, 0, 0), 0.2).clearance_m));
  EXPECT_TRUE(std::isnan(world.sphereClearance(Eigen::Vector3d::Zero(), -1.0).clearance_m));
  EXPECT_FALSE(world.sphereCollides(Eigen::Vector3d(2.05, 0, 0), NAN));
}

TEST(CollisionTest, AgentPairsMatchBruteForce) {
  auto rng = flip_test::seededRng(12);
  const double radius = 0.3;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial * 6;
    std::vector<Eigen::Vector3d> positions;
    for (int i = 0; i < n; ++i) positions.push_back(flip_test::randomVector(rng, 3, -3.0, 3.0));
    if (trial % 4 == 1) {  // a line across the sweep axis: every agent shares one x
      for (auto& p : positions) p.x() = 0.5;
    }
    const AgentPairCheck check = checkAgentPairs(positions, radius);
    std::vector<std::pair<int, int>> expected;
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        const double d = (positions[a] - positions[b]).norm() - 2.0 * radius;
        best = std::min(best, d);
        if (d < 0.0) expected.emplace_back(a, b);
      }
    }
    ASSERT_EQ(check.colliding.size(), expected.size()) << "trial " << trial;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(check.colliding[k].first, expected[k].first);
      EXPECT_EQ(check.colliding[k].second, expected[k].second);
      EXPECT_LT(check.colliding[k].distance_m, 0.0);
    }
    EXPECT_NEAR(check.closest.distance_m, best, 1e-12) << "trial " << trial;
    const auto& c = check.closest;
    EXPECT_NEAR((positions[c.first] - positions[c.second]).norm() - 2.0 * radius, best, 1e-12);
  }
}

TEST(CollisionTest, AgentPairsNeedTwoFiniteAgents) {
  EXPECT_EQ(checkAgentPairs({Eigen::Vector3d::Zero()}, 0.2).closest.first, -1);
  const AgentPairCheck check = checkAgentPairs(
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0.3, 0, 0)}, 0.2);
  ASSERT_EQ(check.colliding.size(), 1u);
  EXPECT_EQ(check.colliding[0].first, 0);
  EXPECT_EQ(check.colliding[0].second, 2);
  EXPECT_NEAR(check.closest.distance_m, -0.1, 1e-12);
}

TEST(CollisionTest, SwarmCheckReportsPairsWallHitsAndClearances) {
  const CollisionWorld world(wall());
  const std::vector<Eigen::Vector3d> positions = {
      Eigen::Vector3d(0.0, 0.0, 0.0),   // 1.85 m from the wall
      Eigen::Vector3d(0.2, 0.0, 0.0),   // overlaps agent 0
      Eigen::Vector3d(1.9, 0.5, 0.0),   // in the wall
      Eigen::Vector3d(NAN, 0.0, 0.0),   // skipped
      Eigen::Vector3d(-3.0, 0.0, 0.0),  // alone
  };
  SwarmCheckParams params;
  params.agent_radius_m = 0.15;
  const SwarmCheck check = world.checkSwarm(positions, params);
  EXPECT_EQ(check.status, CollisionStatus::kSkippedNonFinite);
  EXPECT_EQ(check.skipped_agents, 1);
  ASSERT_EQ(check.colliding_pairs.size(), 1u);
  EXPECT_EQ(check.colliding_pairs[0].first, 0);
  EXPECT_EQ(check.colliding_pairs[0].second, 1);
  EXPECT_NEAR(check.closest_pair.distance_m, 0.2 - 0.3, 1e-12);
  ASSERT_EQ(check.obstacle_collisions, std::vector<int>{2});
  ASSERT_EQ(check.obstacle_clearance_m.size(), positions.size());
  EXPECT_NEAR(check.obstacle_clearance_m[0], 1.85, 1e-6);
  EXPECT_DOUBLE_EQ(check.obstacle_clearance_m[4], params.max_clearance_m);  // 4.85 m, capped
  EXPECT_LE(check.obstacle_clearance_m[2], 0.0);
  EXPECT_TRUE(std::isnan(check.obstacle_clearance_m[3]));
  EXPECT_EQ(check.min_clearance_agent, 2);

  params.compute_clearance = false;
  const SwarmCheck fast = world.checkSwarm(positions, params);
  EXPECT_EQ(fast.obstacle_collisions, std::vector<int>{2});
  EXPECT_TRUE(std::isinf(fast.obstacle_clearance_m[0]));
}

TEST(CollisionTest, SwarmCheckRejectsBadParams) {
  const CollisionWorld world(wall());
  SwarmCheckParams params;
  params.agent_radius_m = 0.0;
  EXPECT_EQ(world.checkSwarm({}, params).status, CollisionStatus::kInvalidParams);
  params.agent_radius_m = 0.15;
  params.max_clearance_m = -1.0;
  const SwarmCheck check =
      world.checkSwarm({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, params);
  EXPECT_EQ(check.status, CollisionStatus::kInvalidParams);
  EXPECT_TRUE(check.colliding_pairs.empty());
}

}  // namespace
}  // namespace flip::world
