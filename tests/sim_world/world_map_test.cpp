// The world's map from a scenario: forest with free start and goal areas, .bt files, empty maps,
// and the message's bounds.
#include "flip/sim_world/world_map.hpp"

#include "flip/world/collision.hpp"
#include "flip/world/map_io.hpp"
#include "world_test_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include "flip_test/temp_dir.hpp"

#include <filesystem>

namespace flip::sim_world {
namespace {

using testing::smallScenario;

// A dense forest right across the flight line, so keep-out boxes have work to do.
scenario::Scenario forestScenario(uint64_t seed) {
  scenario::Scenario s = smallScenario(8);
  s.agents.start_center = Eigen::Vector3d(0.0, 0.0, 2.0);
  s.agents.goal_center = Eigen::Vector3d(12.0, 0.0, 2.0);
  s.world.map.kind = scenario::MapKind::kForest;
  scenario::ForestSpec& f = s.world.map.forest;
  f.region_min = Eigen::Vector3d(-4.0, -5.0, 0.0);
  f.region_max = Eigen::Vector3d(16.0, 5.0, 5.0);
  f.obstacle_count = 60;
  f.radius_min_m = 0.2;
  f.radius_max_m = 0.3;
  f.height_min_m = 5.0;
  f.height_max_m = 5.0;
  f.seed = seed;
  f.resolution_m = 0.1;
  return s;
}

bool leafTouches(const octomap::OcTree& tree, const world::Aabb& box) {
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) {
      continue;
    }
    const double h = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if (world::Aabb{c.array() - h, c.array() + h}.intersects(box)) {
      return true;
    }
  }
  return false;
}

TEST(WorldMapTest, AForestKeepsTheStartAndGoalAreasFree) {
  const scenario::Scenario s = forestScenario(3);
  const Result<WorldMap> map = buildWorldMap(s);
  ASSERT_TRUE(map.ok()) << map.error().message;
  EXPECT_GT(map->tree->getNumLeafNodes(), 0u);
  const Result<std::vector<world::Aabb>> boxes = keepOutBoxes(s, MapParams{});
  ASSERT_TRUE(boxes.ok());
  ASSERT_EQ(boxes->size(), 2u);
  for (const world::Aabb& box : *boxes) {
    EXPECT_FALSE(leafTouches(*map->tree, box));
  }
  const world::CollisionWorld collision(map->tree);
  const Result<std::vector<Eigen::Vector3d>> points = flightPoints(s);
  ASSERT_TRUE(points.ok());
  EXPECT_EQ(points->size(), 16u);
  for (const Eigen::Vector3d& p : *points) {
    EXPECT_FALSE(collision.sphereCollides(p, s.agents.radius_m + 0.5)) << p.transpose();
    EXPECT_TRUE((p.array() > map->message.bounds_min.array()).all()) << p.transpose();
    EXPECT_TRUE((p.array() < map->message.bounds_max.array()).all()) << p.transpose();
  }
  EXPECT_EQ(map->message.source, "generated:forest");
  EXPECT_EQ(map->message.seed, 3u);
  EXPECT_DOUBLE_EQ(map->message.resolution, 0.1);
}

TEST(WorldMapTest, TheSameSeedGivesTheSameBytesAndAnotherSeedAnotherForest) {
  const Result<WorldMap> a = buildWorldMap(forestScenario(5));
  const Result<WorldMap> b = buildWorldMap(forestScenario(5));
  const Result<WorldMap> c = buildWorldMap(forestScenario(6));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->message.octomap_binary, b->message.octomap_binary);
  EXPECT_NE(a->message.octomap_binary, c->message.octomap_binary);
}

TEST(WorldMapTest, CommandedGoalsAreKeptFreeToo) {
  scenario::Scenario s = forestScenario(4);
  scenario::CommandSpec c;
  c.at_s = 3.0;
  c.goal_center = Eigen::Vector3d(6.0, 2.0, 2.0);
  s.commands = {c};
  const Result<std::vector<world::Aabb>> boxes = keepOutBoxes(s, MapParams{});
  ASSERT_TRUE(boxes.ok());
  ASSERT_EQ(boxes->size(), 3u);
  const Result<WorldMap> map = buildWorldMap(s);
  ASSERT_TRUE(map.ok());
  EXPECT_FALSE(leafTouches(*map->tree, (*boxes)[2]));
}

TEST(WorldMapTest, TallTrunksSpanFloorToCeiling) {
  const world::ForestParams p = forestParams(forestScenario(1), {});
  EXPECT_TRUE(p.floor_to_ceiling);
  scenario::Scenario s = forestScenario(1);
  s.world.map.forest.height_min_m = 2.0;
  s.world.map.forest.height_max_m = 3.0;
  const world::ForestParams q = forestParams(s, {});
  EXPECT_FALSE(q.floor_to_ceiling);
  EXPECT_EQ(q.height_min_m, 2.0);
  EXPECT_EQ(q.cylinder_count, 60);
  EXPECT_NEAR(q.min_center_distance_m, 2.0 * (0.3 + 0.15), 1e-12);
}

TEST(WorldMapTest, AnEmptyMapHasNoObstacleAndCoversTheFlight) {
  const scenario::Scenario s = smallScenario(2);
  const Result<WorldMap> map = buildWorldMap(s);
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map->tree->size(), 0u);
  EXPECT_FALSE(map->message.octomap_binary.empty());
  EXPECT_EQ(map->message.source, "generated:empty");
  EXPECT_LE(map->message.bounds_min.x(), -0.9);
  EXPECT_GE(map->message.bounds_max.x(), 10.9);
  EXPECT_EQ(map->message.bounds_min.z(), 0.0);
  EXPECT_GT(map->message.bounds_max.z(), 2.9);
  const Result<std::shared_ptr<octomap::OcTree>> back = world::deserializeOctree(
      std::string_view(reinterpret_cast<const char*>(map->message.octomap_binary.data()),
                       map->message.octomap_binary.size()),
      "message");
  EXPECT_TRUE(back.ok());
}

TEST(WorldMapTest, AnOctomapFileIsLoadedAndAMissingOneIsAnErrorNamingIt) {
  const Result<WorldMap> forest = buildWorldMap(forestScenario(2));
  ASSERT_TRUE(forest.ok());
  const flip_test::TempDir temp("world_map");
  const std::filesystem::path file = temp / "forest.bt";
  ASSERT_TRUE(world::saveOctree(*forest->tree, file.string()).ok());
  scenario::Scenario s = smallScenario(8);
  s.world.map.kind = scenario::MapKind::kOctomap;
  s.world.map.octomap_file = file.string();
  const Result<WorldMap> loaded = buildWorldMap(s);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->message.octomap_binary, forest->message.octomap_binary);
  EXPECT_EQ(loaded->message.source, file.string());
  EXPECT_LE(loaded->message.bounds_min.x(), -4.0 + 1e-9);
  std::filesystem::remove(file);
  const Result<WorldMap> missing = buildWorldMap(s);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find(file.string()), std::string::npos);
  EXPECT_EQ(missing.error().message.rfind("world.map.octomap_file", 0), 0u);
}

}  // namespace
}  // namespace flip::sim_world
