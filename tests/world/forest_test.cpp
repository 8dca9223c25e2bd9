// Tests of the seeded forest generator and the obstacle rasterizer.
#include "flip/world/forest.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>

#include "flip/world/map_io.hpp"

namespace flip::world {
namespace {

ForestParams smallForest(std::uint64_t seed) {
  ForestParams p;
  p.region = Aabb{Eigen::Vector3d(-6.0, -4.0, 0.0), Eigen::Vector3d(6.0, 4.0, 3.0)};
  p.cylinder_count = 20;
  p.ring_count = 3;
  p.seed = seed;
  return p;
}

bool occupiedAt(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
  return node != nullptr && tree.isNodeOccupied(node);
}

TEST(ForestTest, SameSeedGivesTheSameMap) {
  const Forest a = generateForest(smallForest(7));
  const Forest b = generateForest(smallForest(7));
  ASSERT_EQ(a.status, ForestStatus::kOk);
  ASSERT_EQ(a.obstacles.cylinders.size(), b.obstacles.cylinders.size());
  for (std::size_t i = 0; i < a.obstacles.cylinders.size(); ++i) {
    EXPECT_EQ(a.obstacles.cylinders[i].center, b.obstacles.cylinders[i].center);
    EXPECT_EQ(a.obstacles.cylinders[i].radius, b.obstacles.cylinders[i].radius);
    EXPECT_EQ(a.obstacles.cylinders[i].z_max, b.obstacles.cylinders[i].z_max);
  }
  ASSERT_EQ(a.obstacles.rings.size(), b.obstacles.rings.size());
  EXPECT_EQ(serializeOctree(*a.tree), serializeOctree(*b.tree));
}

TEST(ForestTest, DifferentSeedsGiveDifferentMaps) {
  const Forest a = generateForest(smallForest(1));
  const Forest b = generateForest(smallForest(2));
  ASSERT_FALSE(a.obstacles.cylinders.empty());
  EXPECT_NE(a.obstacles.cylinders.front().center, b.obstacles.cylinders.front().center);
  EXPECT_NE(serializeOctree(*a.tree), serializeOctree(*b.tree));
}

TEST(ForestTest, KeepOutBoxesStayFree) {
  ForestParams p = smallForest(3);
  p.cylinder_count = 60;
  p.min_center_distance_m = 0.5;
  p.ring_count = 10;
  p.keep_out = {Aabb{Eigen::Vector3d(-6.0, -1.0, 0.0), Eigen::Vector3d(-4.0, 1.0, 3.0)},
                Aabb{Eigen::Vector3d(3.0, -2.0, 0.5), Eigen::Vector3d(6.0, 2.0, 2.5)}};
  const Forest forest = generateForest(p);
  ASSERT_NE(forest.tree, nullptr);
  ASSERT_GT(forest.obstacles.cylinders.size(), 20u);
  std::size_t occupied = 0;
  for (auto it = forest.tree->begin_leafs(); it != forest.tree->end_leafs(); ++it) {
    if (!forest.tree->isNodeOccupied(*it)) continue;
    ++occupied;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Aabb leaf{c.array() - 0.5 * it.getSize(), c.array() + 0.5 * it.getSize()};
    for (const Aabb& k : p.keep_out) {
      ASSERT_FALSE(leaf.intersects(k)) << "leaf at " << c.transpose();
    }
  }
  EXPECT_GT(occupied, 0u);
}

TEST(ForestTest, CylindersRespectRangesAndSpacing) {
  ForestParams p = smallForest(11);
  p.cylinder_count = 25;
  const Forest forest = generateForest(p);
  ASSERT_EQ(forest.status, ForestStatus::kOk);
  ASSERT_EQ(forest.obstacles.cylinders.size(), 25u);
  const auto& cyl = forest.obstacles.cylinders;
  for (std::size_t i = 0; i < cyl.size(); ++i) {
    EXPECT_GE(cyl[i].radius, p.radius_min_m);
    EXPECT_LE(cyl[i].radius, p.radius_max_m);
    const double height = cyl[i].z_max - cyl[i].z_min;
    EXPECT_GE(height, p.height_min_m - 1e-12);
    EXPECT_LE(height, p.height_max_m + 1e-12);
    EXPECT_TRUE(p.region.contains(Eigen::Vector3d(cyl[i].center.x(), cyl[i].center.y(), 1.0)));
    for (std::size_t j = i + 1; j < cyl.size(); ++j) {
      EXPECT_GE((cyl[i].center - cyl[j].center).norm(), p.min_center_distance_m);
    }
  }
}

TEST(ForestTest, DensitySetsTheCylinderCount) {
  ForestParams p = smallForest(5);
  p.cylinder_density_per_m2 = 0.25;  // 12 m x 8 m -> 24
  p.ring_count = 0;
  const Forest forest = generateForest(p);
  EXPECT_EQ(forest.requested_cylinders, 24);
  EXPECT_EQ(forest.obstacles.cylinders.size(), 24u);
}

TEST(ForestTest, FloorToCeilingCylindersSpanTheRegion) {
  ForestParams p = smallForest(9);
  p.floor_to_ceiling = true;
  p.ring_count = 0;
  const Forest forest = generateForest(p);
  ASSERT_FALSE(forest.obstacles.cylinders.empty());
  for (const Cylinder& c : forest.obstacles.cylinders) {
    EXPECT_EQ(c.z_min, p.region.min.z());
    EXPECT_EQ(c.z_max, p.region.max.z());
    EXPECT_TRUE(occupiedAt(*forest.tree, Eigen::Vector3d(c.center.x(), c.center.y(), 2.95)));
  }
}

TEST(ForestTest, RasterizedCylinderMatchesItsGeometry) {
  ObstacleSet set;
  set.cylinders.push_back(Cylinder{Eigen::Vector2d(1.0, 2.0), 0.5, 0.0, 2.0});
  const Aabb clip{Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 5)};
  const auto tree = rasterize(set, 0.1, clip);
  ASSERT_NE(tree, nullptr);
  EXPECT_TRUE(occupiedAt(*tree, Eigen::Vector3d(1.0, 2.0, 1.0)));
  EXPECT_TRUE(occupiedAt(*tree, Eigen::Vector3d(1.4, 2.0, 1.95)));
  EXPECT_FALSE(occupiedAt(*tree, Eigen::Vector3d(1.6, 2.0, 1.0)));
  EXPECT_FALSE(occupiedAt(*tree, Eigen::Vector3d(1.0, 2.0, 2.05)));
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    // Every occupied leaf (pruned leaves included) lies inside the cylinder's cell-grown bounds.
    const double r = std::hypot(it.getX() - 1.0, it.getY() - 2.0);
    EXPECT_LE(r, 0.5 + it.getSize());
    EXPECT_LE(it.getZ(), 2.0);
  }
}

TEST(ForestTest, ThinRingsHaveNoHoles) {
  ObstacleSet set;
  Ring ring;
  ring.center = Eigen::Vector3d(0.0, 0.0, 2.0);
  ring.half_width = 1.1;
  ring.half_height = 0.9;
  ring.tube_radius = 0.01;
  ring.yaw = 0.4;
  ring.tilt = 0.2;
  set.rings.push_back(ring);
  const auto tree = rasterize(set, 0.1, Aabb{Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(3, 3, 4)});
  ASSERT_NE(tree, nullptr);
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(ring.yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(ring.tilt, Eigen::Vector3d::UnitY()))
                                       .toRotationMatrix();
  for (int i = 0; i < 720; ++i) {
    const double a = 6.283185307179586 * i / 720.0 + 0.001;
    const Eigen::Vector3d p =
        ring.center + rotation * Eigen::Vector3d(0.0, ring.half_width * std::cos(a),
                                                 ring.half_height * std::sin(a));
    // The leaf at p, or one within 1e-3 m (p may sit on a face the polyline crosses next door).
    bool hit = occupiedAt(*tree, p);
    for (int axis = 0; axis < 3 && !hit; ++axis) {
      hit = occupiedAt(*tree, p + 1e-3 * Eigen::Vector3d::Unit(axis)) ||
            occupiedAt(*tree, p - 1e-3 * Eigen::Vector3d::Unit(axis));
    }
    ASSERT_TRUE(hit) << "hole at angle " << a;
  }
  EXPECT_FALSE(occupiedAt(*tree, ring.center));
}

TEST(ForestTest, RejectsInvalidParams) {
  ForestParams bad_resolution = smallForest(1);
  bad_resolution.resolution_m = 0.0;
  EXPECT_EQ(generateForest(bad_resolution).status, ForestStatus::kInvalidParams);
  ForestParams bad_radius = smallForest(1);
  bad_radius.radius_min_m = 0.5;
  bad_radius.radius_max_m = 0.2;
  EXPECT_EQ(generateForest(bad_radius).status, ForestStatus::kInvalidParams);
  ForestParams bad_region = smallForest(1);
  bad_region.region.max.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(generateForest(bad_region).status, ForestStatus::kInvalidParams);
  ForestParams bad_count = smallForest(1);
  bad_count.cylinder_count = -1;
  const Forest forest = generateForest(bad_count);
  EXPECT_EQ(forest.status, ForestStatus::kInvalidParams);
  EXPECT_EQ(forest.tree, nullptr);
  EXPECT_EQ(rasterize(ObstacleSet{}, -1.0, bad_count.region), nullptr);
}

TEST(ForestTest, ReportsIncompleteWhenTheRegionIsFull) {
  ForestParams p = smallForest(4);
  p.region = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 3)};
  p.cylinder_count = 50;
  p.ring_count = 0;
  p.max_attempts_per_obstacle = 20;
  const Forest forest = generateForest(p);
  EXPECT_EQ(forest.status, ForestStatus::kIncomplete);
  EXPECT_LT(forest.obstacles.cylinders.size(), 50u);
  EXPECT_GT(forest.obstacles.cylinders.size(), 0u);
  EXPECT_NE(forest.tree, nullptr);
}

TEST(ForestTest, Uniform01StaysInTheUnitInterval) {
  EXPECT_EQ(uniform01(0), 0.0);
  EXPECT_LT(uniform01(std::numeric_limits<std::uint64_t>::max()), 1.0);
  EXPECT_NEAR(uniform01(std::uint64_t{1} << 63), 0.5, 1e-15);
}

}  // namespace
}  // namespace flip::world
