// agent::buildObstacleField: the world's map sample into the planner's signed ESDF.
#include "flip/agent/obstacle_field.hpp"

#include <gtest/gtest.h>

#include "column_map.hpp"
#include "flip/world/map_io.hpp"

namespace flip::agent {
namespace {

protocol::ObstacleMap mapWithAColumn() { return testing::mapWithAColumn(0.0, 3.0, 5.0); }

TEST(ObstacleFieldTest, TheGridCoversTheBoundsPlusTheMarginOnCellCorners) {
  protocol::ObstacleMap map;
  map.bounds_min = Eigen::Vector3d(-10.05, -3.0, 0.0);
  map.bounds_max = Eigen::Vector3d(10.05, 3.0, 0.5);
  const world::EsdfParams p = esdfParamsFor(map, 0.2);
  EXPECT_NEAR(p.bounds.min.x(), -14.2, 1e-9);
  EXPECT_NEAR(p.bounds.max.x(), 14.2, 1e-9);
  EXPECT_NEAR(p.bounds.min.y(), -7.0, 1e-9);
  EXPECT_NEAR(p.bounds.max.z(), 1.0, 1e-9);  // at least 1 m high
  EXPECT_TRUE(p.floor_enabled);
  EXPECT_TRUE(p.ceiling_enabled);
  EXPECT_DOUBLE_EQ(p.ceiling_z_m, p.bounds.max.z());
}

TEST(ObstacleFieldTest, DistancesGrowAwayFromTheColumn) {
  auto field = buildObstacleField(mapWithAColumn());
  ASSERT_TRUE(field.ok()) << field.error().message;
  const double near = (*field)->distance(Eigen::Vector3d(0.8, 0.0, 1.5), nullptr);
  const double far = (*field)->distance(Eigen::Vector3d(3.0, 0.0, 1.5), nullptr);
  EXPECT_GT(near, 0.2);
  EXPECT_LT(near, 0.8);
  EXPECT_GT(far, near);
  EXPECT_LT((*field)->distance(Eigen::Vector3d(0.0, 0.0, 1.5), nullptr), 0.0);  // inside: negative
}

TEST(ObstacleFieldTest, GarbageBytesAreAnErrorNamingTheTopic) {
  protocol::ObstacleMap map = mapWithAColumn();
  map.octomap_binary.assign(100, 0x5a);
  auto field = buildObstacleField(map);
  ASSERT_FALSE(field.ok());
  EXPECT_NE(field.error().message.find("rt/flip/map"), std::string::npos) << field.error().message;
}

}  // namespace
}  // namespace flip::agent
