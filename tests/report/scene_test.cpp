#include "flip/report/scene.hpp"

#include "flip/report/base64.hpp"

#include <gtest/gtest.h>

namespace flip::report {
namespace {

std::shared_ptr<octomap::OcTree> block(double resolution) {
  world::ObstacleSet set;
  set.boxes.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 1)});
  return world::rasterize(set, resolution, {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(3, 3, 2)});
}

TEST(SceneTest, AllOccupiedLeavesWhenTheyFit) {
  const auto tree = block(0.25);
  const VoxelCloud cloud = occupiedVoxels(*tree, 100000);
  double volume = 0.0;
  for (float s : cloud.sizes) volume += static_cast<double>(s) * s * s;
  EXPECT_NEAR(volume, 4.0, 0.6);  // the 2 x 2 x 1 block, pruned leaves counted by their size
  EXPECT_EQ(cloud.centers.size(), 3 * cloud.count());
  EXPECT_EQ(cloud.depth, static_cast<int>(tree->getTreeDepth()));
}

TEST(SceneTest, CoarserLevelsWhenTheLeavesDoNotFit) {
  const auto tree = block(0.05);
  const VoxelCloud fine = occupiedVoxels(*tree, 1000000);
  const VoxelCloud coarse = occupiedVoxels(*tree, 50);
  EXPECT_GT(fine.count(), 50u);
  EXPECT_LE(coarse.count(), 50u);
  EXPECT_GT(coarse.count(), 0u);
  EXPECT_LT(coarse.depth, fine.depth);
}

TEST(SceneTest, ObstaclesAsArraysForThePage) {
  world::ObstacleSet set;
  set.cylinders.push_back({Eigen::Vector2d(1, 2), 0.3, 0.0, 5.0});
  set.rings.push_back({Eigen::Vector3d(4, 5, 6), 1.0, 1.2, 0.1, 0.2, 0.3});
  set.boxes.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3)});
  const nlohmann::json none = obstaclesJson(set, nullptr);
  EXPECT_EQ(none["cylinders"][0], nlohmann::json({1.0, 2.0, 0.3, 0.0, 5.0}));
  EXPECT_EQ(none["rings"][0].size(), 8u);
  EXPECT_EQ(none["boxes"][0], nlohmann::json({0.0, 0.0, 0.0, 1.0, 2.0, 3.0}));
  EXPECT_TRUE(none["voxels"].is_null());
  VoxelCloud cloud;
  cloud.centers = {1, 2, 3};
  cloud.sizes = {0.5f};
  const nlohmann::json with = obstaclesJson({}, &cloud);
  EXPECT_EQ(with["voxels"]["count"], 1);
  EXPECT_EQ(with["voxels"]["centers"], encodeFloat32({1, 2, 3}));
}

}  // namespace
}  // namespace flip::report
