// SampleEvaluator on synthetic ground truth: a Sim(3) image of the formation scores 0, a
// collapsed swarm scores its mean radius, flagged agents leave the normal set, and the closest
// pair and the obstacle clearance match the geometry.
#include "flip/recorder/sample_metrics.hpp"

#include "flip/planning/formations.hpp"
#include "flip/world/forest.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace flip::recorder {
namespace {

Eigen::Matrix3Xd cube(int n, double spacing = 1.8) {
  planning::FormationSpec spec;
  spec.agents = n;
  spec.spacing_m = spacing;
  return planning::makeFormation(spec).value();
}

// Agent i at s R desired_i + t, ids in reverse order (the evaluator must not rely on order).
protocol::GroundTruth sampleOf(const Eigen::Matrix3Xd& points, double sim_time = 1.0) {
  protocol::GroundTruth g;
  g.sim_time = sim_time;
  for (int i = static_cast<int>(points.cols()) - 1; i >= 0; --i) {
    protocol::AgentState a;
    a.id = static_cast<uint32_t>(i);
    a.position = points.col(i);
    g.agents.push_back(a);
  }
  return g;
}

Eigen::Matrix3Xd similar(const Eigen::Matrix3Xd& desired, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  const double s = 0.5 + std::abs(u(rng));
  const Eigen::Vector3d t(10.0 * u(rng), 10.0 * u(rng), 2.0 + u(rng));
  return ((s * q.toRotationMatrix()) * desired).colwise() + t;
}

double meanRadius(const Eigen::Matrix3Xd& p) {
  const Eigen::Vector3d c = p.rowwise().mean();
  return (p.colwise() - c).colwise().norm().mean();
}

double bruteMinDistance(const Eigen::Matrix3Xd& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.cols(); ++i) {
    for (int j = 0; j < i; ++j) best = std::min(best, (p.col(i) - p.col(j)).norm());
  }
  return best;
}

TEST(SampleEvaluatorTest, PerfectFormationUnderAnySimilarityHasZeroError) {
  std::mt19937_64 rng = flip_test::seededRng(7);
  const Eigen::Matrix3Xd desired = cube(20);
  SampleEvaluator evaluator;
  ASSERT_TRUE(evaluator.setDesired(desired));
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3Xd actual = similar(desired, rng);
    const SampleMetrics m = evaluator.evaluate(sampleOf(actual));
    EXPECT_EQ(m.status, SampleStatus::kOk);
    EXPECT_EQ(m.agents, 20);
    EXPECT_EQ(m.normal_agents, 20);
    EXPECT_NEAR(m.e_dist.value, 0.0, 1e-9);
    EXPECT_NEAR(m.e_dist_normal.value, 0.0, 1e-9);
    EXPECT_NEAR(m.laplacian, 0.0, 1e-9);
  }
}

TEST(SampleEvaluatorTest, CollapsedSwarmScoresTheDesiredMeanRadius) {
  std::mt19937_64 rng = flip_test::seededRng(11);
  std::normal_distribution<double> noise(0.0, 1e-3);
  const Eigen::Matrix3Xd desired = cube(20);
  Eigen::Matrix3Xd collapsed(3, 20);
  for (int i = 0; i < 20; ++i) {
    collapsed.col(i) =
        Eigen::Vector3d(5.0, 1.0, 2.0) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
  SampleEvaluator evaluator;
  ASSERT_TRUE(evaluator.setDesired(desired));
  const double radius = meanRadius(desired);
  EXPECT_GT(radius, 1.0);
  // Exactly on one point: the best fit maps it to the desired centroid (docs/metrics.md).
  Eigen::Matrix3Xd point(3, 20);
  point.colwise() = Eigen::Vector3d(5.0, 1.0, 2.0);
  const SampleMetrics exact = evaluator.evaluate(sampleOf(point));
  EXPECT_EQ(exact.e_dist.status, planning::FormationErrorStatus::kDegenerate);
  EXPECT_NEAR(exact.e_dist.value, radius, 1e-9);
  // Millimetre noise around it: the scale can blow the noise up, but not into a cube.
  const SampleMetrics m = evaluator.evaluate(sampleOf(collapsed));
  EXPECT_GT(m.e_dist.value, 0.75 * radius);
  EXPECT_LE(m.e_dist.value, radius + 1e-6);
  EXPECT_LT(m.min_agent_distance_m, 0.02);
}

TEST(SampleEvaluatorTest, AbnormalAgentsAreExcludedFromTheNormalErrorButSilentOnesNot) {
  std::mt19937_64 rng = flip_test::seededRng(3);
  const Eigen::Matrix3Xd desired = cube(20);
  Eigen::Matrix3Xd actual = similar(desired, rng);
  actual.col(4) += Eigen::Vector3d(6.0, -3.0, 1.0);
  actual.col(9) += Eigen::Vector3d(-4.0, 5.0, 0.0);
  protocol::GroundTruth g = sampleOf(actual);
  for (protocol::AgentState& a : g.agents) {
    if (a.id == 4) a.flags = protocol::kAgentAbnormal;
    if (a.id == 9) a.flags = protocol::kAgentDown | protocol::kAgentAbnormal;    // crashed
    if (a.id == 12) a.flags = protocol::kAgentDown | protocol::kAgentColliding;  // silent, in place
  }
  SampleEvaluator evaluator;
  ASSERT_TRUE(evaluator.setDesired(desired));
  const SampleMetrics m = evaluator.evaluate(g);
  EXPECT_EQ(m.agents, 20);
  EXPECT_EQ(m.normal_agents, 18);
  EXPECT_EQ(m.abnormal_agents, 2);
  EXPECT_EQ(m.down_agents, 2);
  EXPECT_EQ(m.colliding_agents, 1);
  EXPECT_EQ(m.e_dist_normal.agents, 18);
  EXPECT_NEAR(m.e_dist_normal.value, 0.0, 1e-9);
  EXPECT_GT(m.e_dist.value, 0.1);
  EXPECT_GT(m.laplacian, 1e-4);
}

TEST(SampleEvaluatorTest, MissingAgentsAreLeftOutAndUnknownIdsCounted) {
  const Eigen::Matrix3Xd desired = cube(10);
  protocol::GroundTruth g = sampleOf(desired);
  g.agents.erase(g.agents.begin());                                     // drops agent 9
  g.agents[0].position.x() = std::numeric_limits<double>::quiet_NaN();  // agent 8
  protocol::AgentState stranger;
  stranger.id = 10;
  g.agents.push_back(stranger);
  SampleEvaluator evaluator;
  ASSERT_TRUE(evaluator.setDesired(desired));
  const SampleMetrics m = evaluator.evaluate(g);
  EXPECT_EQ(m.status, SampleStatus::kMissingAgents);
  EXPECT_EQ(m.agents, 8);
  EXPECT_EQ(m.unknown_agents, 1);
  EXPECT_NEAR(m.e_dist.value, 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(m.laplacian));
}

TEST(SampleEvaluatorTest, ClosestPairIsTheBruteForceMinimumOverFlyingAgents) {
  std::mt19937_64 rng = flip_test::seededRng(5);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  Eigen::Matrix3Xd p(3, 30);
  for (int i = 0; i < 30; ++i) p.col(i) = Eigen::Vector3d(u(rng), u(rng), 2.0 + 0.3 * u(rng));
  SampleEvaluator evaluator;
  ASSERT_TRUE(evaluator.setDesired(cube(30)));
  protocol::GroundTruth g = sampleOf(p);
  SampleMetrics m = evaluator.evaluate(g);
  EXPECT_NEAR(m.min_agent_distance_m, bruteMinDistance(p), 1e-12);
  EXPECT_NEAR((p.col(m.closest_first) - p.col(m.closest_second)).norm(), m.min_agent_distance_m,
              1e-12);

  // A crashed agent (down and abnormal) sitting on another one does not count.
  p.col(7) = p.col(3) + Eigen::Vector3d(0.01, 0.0, 0.0);
  g = sampleOf(p);
  for (protocol::AgentState& a : g.agents) {
    if (a.id == 7) a.flags = protocol::kAgentDown | protocol::kAgentAbnormal;
  }
  Eigen::Matrix3Xd flying(3, 29);
  for (int i = 0, k = 0; i < 30; ++i) {
    if (i != 7) flying.col(k++) = p.col(i);
  }
  m = evaluator.evaluate(g);
  EXPECT_NEAR(m.min_agent_distance_m, bruteMinDistance(flying), 1e-12);
}

TEST(SampleEvaluatorTest, ClearanceFollowsTheDistanceToAWallAndIgnoresCrashedAgents) {
  world::ObstacleSet set;
  set.boxes.push_back(world::Aabb{Eigen::Vector3d(5.0, -5.0, 0.0), Eigen::Vector3d(5.4, 5.0, 4.0)});
  const world::Aabb clip{Eigen::Vector3d(-10.0, -10.0, 0.0), Eigen::Vector3d(10.0, 10.0, 5.0)};
  std::shared_ptr<const octomap::OcTree> tree = world::rasterize(set, 0.1, clip);
  ASSERT_TRUE(tree);
  SampleMetricsParams params;
  params.agent_radius_m = 0.2;
  SampleEvaluator evaluator(params);
  ASSERT_TRUE(evaluator.setDesired(cube(4)));
  EXPECT_TRUE(std::isnan(evaluator.evaluate(sampleOf(cube(4))).min_obstacle_clearance_m));
  evaluator.setObstacles(std::make_shared<const world::CollisionWorld>(tree));

  Eigen::Matrix3Xd p(3, 4);
  p << 0.0, 1.0, 3.5, 4.2,  //
      0.0, 0.0, 0.0, 0.0,   //
      2.0, 2.0, 2.0, 2.0;
  protocol::GroundTruth g = sampleOf(p);
  SampleMetrics m = evaluator.evaluate(g);
  // Agent 3's surface is 5.0 - 4.2 - 0.2 = 0.6 m from the wall (within half a leaf).
  EXPECT_NEAR(m.min_obstacle_clearance_m, 0.6, 0.06);
  EXPECT_EQ(m.min_clearance_agent, 3);

  for (protocol::AgentState& a : g.agents) {
    if (a.id == 3) a.flags = protocol::kAgentDown;  // silent: still there
  }
  EXPECT_EQ(evaluator.evaluate(g).min_clearance_agent, 3);
  for (protocol::AgentState& a : g.agents) {
    if (a.id == 3) a.flags = protocol::kAgentDown | protocol::kAgentAbnormal;  // crashed
  }
  m = evaluator.evaluate(g);
  EXPECT_NEAR(m.min_obstacle_clearance_m, 5.0 - 3.5 - 0.2, 0.06);
  EXPECT_EQ(m.min_clearance_agent, 2);
}

TEST(SampleEvaluatorTest, ClearanceIsCappedAndTheCapIsAParameter) {
  world::ObstacleSet set;
  set.boxes.push_back(world::Aabb{Eigen::Vector3d(8.0, -5.0, 0.0), Eigen::Vector3d(8.4, 5.0, 4.0)});
  const world::Aabb clip{Eigen::Vector3d(-10.0, -10.0, 0.0), Eigen::Vector3d(10.0, 10.0, 5.0)};
  auto obstacles = std::make_shared<const world::CollisionWorld>(world::rasterize(set, 0.1, clip));
  for (double cap : {1.0, 2.0}) {
    SampleMetricsParams params;
    params.max_clearance_m = cap;
    SampleEvaluator evaluator(params);
    ASSERT_TRUE(evaluator.setDesired(cube(8)));
    evaluator.setObstacles(obstacles);
    const Eigen::Matrix3Xd p = cube(8).colwise() + Eigen::Vector3d(0.0, 0.0, 2.0);
    EXPECT_DOUBLE_EQ(evaluator.evaluate(sampleOf(p)).min_obstacle_clearance_m, cap);
  }
}

TEST(SampleEvaluatorTest, RejectsAnUnusableDesiredFormation) {
  SampleEvaluator evaluator;
  EXPECT_EQ(evaluator.evaluate(sampleOf(cube(4))).status, SampleStatus::kNoDesired);
  EXPECT_FALSE(evaluator.setDesired(Eigen::Matrix3Xd(3, 0)));
  Eigen::Matrix3Xd bad = cube(4);
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(evaluator.setDesired(bad));
  EXPECT_EQ(evaluator.agents(), 0);
  protocol::GroundTruth empty;
  ASSERT_TRUE(evaluator.setDesired(cube(4)));
  EXPECT_EQ(evaluator.evaluate(empty).status, SampleStatus::kEmpty);
}

}  // namespace
}  // namespace flip::recorder
