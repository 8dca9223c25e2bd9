// Start and goal positions against the map: below the ground, outside an OctoMap file's extent,
// inside an obstacle; each agent reported once per formation, and the report bounded.
#include "flip/sim_world/placement_check.hpp"

#include "flip/scenario/formation.hpp"
#include "world_test_support.hpp"

#include <gtest/gtest.h>

namespace flip::sim_world {
namespace {

using testing::smallScenario;

WorldMap mapWith(const std::vector<Eigen::Vector3d>& occupied) {
  WorldMap map;
  map.tree = std::make_shared<octomap::OcTree>(0.1);
  for (const Eigen::Vector3d& p : occupied) {
    for (double dx = -0.3; dx <= 0.3; dx += 0.1) {
      for (double dy = -0.3; dy <= 0.3; dy += 0.1) {
        for (double dz = -0.3; dz <= 0.3; dz += 0.1) {
          map.tree->updateNode(
              octomap::point3d(static_cast<float>(p.x() + dx), static_cast<float>(p.y() + dy),
                               static_cast<float>(p.z() + dz)),
              true);
        }
      }
    }
  }
  return map;
}

TEST(PlacementCheckTest, AFreeFormationHasNoProblem) {
  const scenario::Scenario s = smallScenario(8);
  EXPECT_TRUE(checkPlacement(s, mapWith({Eigen::Vector3d(5, 0, 2)})).empty());
}

TEST(PlacementCheckTest, ReportsAgentsBelowTheGroundAndInsideAnObstacle) {
  scenario::Scenario s = smallScenario(8);  // a 2x2x2 cube, 1.8 m spacing, centred at z = 2
  s.agents.start_center.z() = 0.5;          // the lower layer at z = -0.4
  const Eigen::Matrix3Xd cube = *scenario::desiredFormation(s.agents.formation, 8);
  const Eigen::Vector3d goal3 = s.agents.goal_center + cube.col(3);
  const std::vector<PlacementProblem> problems = checkPlacement(s, mapWith({goal3}));
  int below = 0;
  int inside = 0;
  for (const PlacementProblem& p : problems) {
    if (p.reason.find("below the ground") != std::string::npos) {
      EXPECT_EQ(p.field, "agents.start_center");
      ++below;
    }
    if (p.reason.find("inside an obstacle") != std::string::npos) {
      EXPECT_EQ(p.field, "agents.goal_center");
      EXPECT_EQ(p.reason.rfind("agent 3 at", 0), 0u) << p.reason;
      ++inside;
    }
  }
  EXPECT_EQ(below, 4);
  EXPECT_EQ(inside, 1);
  EXPECT_EQ(problems.size(), 5u);
}

TEST(PlacementCheckTest, AGoalCommandIsCheckedAndAnOctomapFileBoundsTheFlight) {
  scenario::Scenario s = smallScenario(8);
  s.world.map.kind = scenario::MapKind::kOctomap;
  scenario::CommandSpec far;
  far.at_s = 2.0;
  far.goal_center = Eigen::Vector3d(40.0, 0.0, 2.0);
  s.commands = {far};
  // The file's known area spans x in [-3, 12], y in [-5.3, 5.3]: the commanded goal is beyond.
  const std::vector<PlacementProblem> problems =
      checkPlacement(s, mapWith({Eigen::Vector3d(-2.7, -5, 5), Eigen::Vector3d(11.7, 5, 5)}));
  ASSERT_EQ(problems.size(), 8u);
  for (const PlacementProblem& p : problems) {
    EXPECT_EQ(p.field, "commands[0]");
    EXPECT_NE(p.reason.find("outside the map's extent"), std::string::npos) << p.reason;
  }
}

TEST(PlacementCheckTest, TheReportIsBoundedPerFormation) {
  scenario::Scenario s = smallScenario(64);
  s.agents.start_center.z() = -50.0;
  s.agents.goal_center.z() = 10.0;
  const std::vector<PlacementProblem> problems = checkPlacement(s, mapWith({}), 10);
  ASSERT_EQ(problems.size(), 11u);
  EXPECT_EQ(problems.back().reason, "and 54 more agents placed so");
}

}  // namespace
}  // namespace flip::sim_world
