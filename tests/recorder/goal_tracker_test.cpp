// GoalTracker: goal and formation changes take effect at their sim time and in time order, bad
// ones are refused, and goalReach counts normal agents near their current goal.
#include "flip/recorder/goal_tracker.hpp"

#include "flip/planning/formations.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <cmath>
#include <random>

namespace flip::recorder {
namespace {

Eigen::Matrix3Xd cube(int n) {
  planning::FormationSpec spec;
  spec.agents = n;
  spec.spacing_m = 1.8;
  return planning::makeFormation(spec).value();
}

protocol::Command goalChange(double at, const Eigen::Vector3d& goal) {
  protocol::Command c;
  c.kind = protocol::CommandKind::kGoalChange;
  c.sim_time = at;
  c.goal = goal;
  return c;
}

protocol::GroundTruth atGoals(const GoalTracker& goals) {
  protocol::GroundTruth g;
  for (int i = 0; i < goals.agents(); ++i) {
    protocol::AgentState a;
    a.id = static_cast<uint32_t>(i);
    a.position = goals.goalOf(i);
    g.agents.push_back(a);
  }
  return g;
}

TEST(GoalTrackerTest, GoalChangeTakesEffectAtItsSimTime) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(8));
  EXPECT_EQ(goals.add(goalChange(5.0, Eigen::Vector3d(0, 30, 2))), CommandOutcome::kQueued);
  EXPECT_FALSE(goals.advanceTo(4.99).goal);
  EXPECT_TRUE(goals.goalCenter().isApprox(Eigen::Vector3d(30, 0, 2)));
  EXPECT_TRUE(goals.advanceTo(5.0).goal);
  EXPECT_TRUE(goals.goalCenter().isApprox(Eigen::Vector3d(0, 30, 2)));
  EXPECT_TRUE(goals.goalOf(3).isApprox(Eigen::Vector3d(0, 30, 2) + cube(8).col(3)));
  EXPECT_EQ(goals.changes(), 1);
  EXPECT_EQ(goals.pending(), 0u);
}

TEST(GoalTrackerTest, CommandsArrivingOutOfOrderApplyInSimTimeOrder) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(8));
  ASSERT_EQ(goals.add(goalChange(8.0, Eigen::Vector3d(3, 3, 3))), CommandOutcome::kQueued);
  ASSERT_EQ(goals.add(goalChange(2.0, Eigen::Vector3d(1, 1, 1))), CommandOutcome::kQueued);
  ASSERT_EQ(goals.add(goalChange(8.0, Eigen::Vector3d(4, 4, 4))), CommandOutcome::kQueued);
  goals.advanceTo(3.0);
  EXPECT_TRUE(goals.goalCenter().isApprox(Eigen::Vector3d(1, 1, 1)));
  goals.advanceTo(100.0);
  EXPECT_TRUE(goals.goalCenter().isApprox(Eigen::Vector3d(4, 4, 4)));  // ties: arrival order
  EXPECT_EQ(goals.changes(), 3);
}

TEST(GoalTrackerTest, FormationChangeReplacesTheDesiredShape) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(8));
  protocol::Command c;
  c.kind = protocol::CommandKind::kFormationChange;
  c.sim_time = 1.0;
  std::mt19937_64 rng = flip_test::seededRng(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 8; ++i) c.formation.emplace_back(u(rng), u(rng), u(rng));
  ASSERT_EQ(goals.add(c), CommandOutcome::kQueued);
  const GoalChange change = goals.advanceTo(1.0);
  EXPECT_TRUE(change.formation);
  EXPECT_FALSE(change.goal);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(goals.desired().col(i).isApprox(c.formation[i]));
}

TEST(GoalTrackerTest, RefusesBadFormationsAndGoalsAndIgnoresOtherCommands) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(8));
  protocol::Command c;
  c.kind = protocol::CommandKind::kFormationChange;
  c.formation.assign(7, Eigen::Vector3d::Zero());
  EXPECT_EQ(goals.add(c), CommandOutcome::kBadFormation);
  c.formation.assign(8, Eigen::Vector3d::Zero());
  c.formation[5].y() = std::nan("");
  EXPECT_EQ(goals.add(c), CommandOutcome::kBadFormation);
  EXPECT_EQ(goals.add(goalChange(1.0, Eigen::Vector3d(0, std::nan(""), 0))),
            CommandOutcome::kBadGoal);
  protocol::Command start;
  start.kind = protocol::CommandKind::kStart;
  EXPECT_EQ(goals.add(start), CommandOutcome::kIgnored);
  EXPECT_EQ(goals.pending(), 0u);
  EXPECT_TRUE(goals.desired().isApprox(cube(8)));
}

TEST(GoalReachTest, CountsNormalAgentsWithinTheTolerance) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(10));
  protocol::GroundTruth g = atGoals(goals);
  g.agents[1].position += Eigen::Vector3d(0.0, 0.49, 0.0);
  g.agents[2].position += Eigen::Vector3d(0.0, 0.0, 0.51);
  g.agents[3].flags = protocol::kAgentAbnormal;
  g.agents[4].flags = protocol::kAgentDown;  // down (its broadcasts stopped) but at its goal
  const GoalReach r = goalReach(g, goals, 0.5);
  EXPECT_EQ(r.normal_agents, 9);
  EXPECT_EQ(r.reached, 8);
  EXPECT_NEAR(r.distance_m[2], 0.51, 1e-12);
}

TEST(GoalReachTest, AgentsAtTheOldGoalHaveNotReachedAfterAGoalChange) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(10));
  const protocol::GroundTruth at_old = atGoals(goals);
  EXPECT_EQ(goalReach(at_old, goals).reached, 10);
  ASSERT_EQ(goals.add(goalChange(20.0, Eigen::Vector3d(30, 10, 2))), CommandOutcome::kQueued);
  goals.advanceTo(20.0);
  const GoalReach r = goalReach(at_old, goals);
  EXPECT_EQ(r.reached, 0);
  EXPECT_NEAR(r.distance_m[0], 10.0, 1e-9);
  EXPECT_EQ(goalReach(atGoals(goals), goals).reached, 10);
}

TEST(GoalReachTest, AbsentAgentsHaveNoDistanceAndDoNotCount) {
  GoalTracker goals(Eigen::Vector3d(30, 0, 2), cube(6));
  protocol::GroundTruth g = atGoals(goals);
  g.agents.pop_back();
  const GoalReach r = goalReach(g, goals);
  EXPECT_EQ(r.normal_agents, 5);
  EXPECT_EQ(r.reached, 5);
  EXPECT_TRUE(std::isnan(r.distance_m[5]));
}

}  // namespace
}  // namespace flip::recorder
