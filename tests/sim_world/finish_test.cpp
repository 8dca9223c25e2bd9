// The end of a flight: duration, or every normal agent held at its goal with nothing pending.
#include "flip/sim_world/finish.hpp"

#include <gtest/gtest.h>

namespace flip::sim_world {
namespace {

Goals twoGoals() {
  Goals g;
  g.center = Eigen::Vector3d(10, 0, 2);
  g.formation.resize(3, 2);
  g.formation.col(0) = Eigen::Vector3d(-1, 0, 0);
  g.formation.col(1) = Eigen::Vector3d(1, 0, 0);
  return g;
}

std::vector<protocol::AgentState> at(const Goals& g, double offset0, uint8_t flags1 = 0) {
  std::vector<protocol::AgentState> a(2);
  for (uint32_t i = 0; i < 2; ++i) {
    a[i].id = i;
    a[i].position = g.goalOf(i);
  }
  a[0].position.y() += offset0;
  a[1].flags = flags1;
  return a;
}

TEST(FinishTest, TheRunEndsAtItsDuration) {
  FinishCondition f(FinishParams{5.0, 0.5, 2.0});
  const Goals g = twoGoals();
  EXPECT_EQ(f.update(4.98, at(g, 3.0), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.update(250 * 0.02, at(g, 3.0), g, true), FinishReason::kDuration);
}

TEST(FinishTest, EveryNormalAgentHoldingItsGoalForTwoSecondsEndsTheRunEarly) {
  FinishCondition f(FinishParams{60.0, 0.5, 2.0});
  const Goals g = twoGoals();
  EXPECT_EQ(f.update(1.0, at(g, 0.6), g, false), FinishReason::kNotYet);
  EXPECT_TRUE(std::isnan(f.atGoalSince()));
  EXPECT_EQ(f.update(1.02, at(g, 0.4), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.atGoalSince(), 1.02);
  EXPECT_EQ(f.update(3.0, at(g, 0.0), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.update(3.02, at(g, 0.0), g, false), FinishReason::kGoalsReached);
}

TEST(FinishTest, LeavingTheGoalRestartsTheHold) {
  FinishCondition f(FinishParams{60.0, 0.5, 2.0});
  const Goals g = twoGoals();
  EXPECT_EQ(f.update(1.0, at(g, 0.0), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.update(2.0, at(g, 0.7), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.update(3.1, at(g, 0.0), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.update(5.0, at(g, 0.0), g, false), FinishReason::kNotYet);
  EXPECT_EQ(f.update(5.1, at(g, 0.0), g, false), FinishReason::kGoalsReached);
}

TEST(FinishTest, AbnormalAndDownAgentsDoNotHoldTheEndBack) {
  const Goals g = twoGoals();
  for (uint8_t flag : {protocol::kAgentAbnormal, protocol::kAgentDown}) {
    FinishCondition f(FinishParams{60.0, 0.5, 2.0});
    std::vector<protocol::AgentState> a = at(g, 0.0, flag);
    a[1].position.x() += 20.0;
    EXPECT_EQ(f.update(1.0, a, g, false), FinishReason::kNotYet);
    EXPECT_EQ(f.update(3.0, a, g, false), FinishReason::kGoalsReached);
    a[1].flags = 0;
    FinishCondition normal(FinishParams{60.0, 0.5, 2.0});
    EXPECT_EQ(normal.update(1.0, a, g, false), FinishReason::kNotYet);
    EXPECT_EQ(normal.update(3.0, a, g, false), FinishReason::kNotYet);
  }
}

TEST(FinishTest, APendingCommandOrNoNormalAgentLeavesOnlyTheDuration) {
  const Goals g = twoGoals();
  FinishCondition f(FinishParams{60.0, 0.5, 2.0});
  EXPECT_EQ(f.update(1.0, at(g, 0.0), g, true), FinishReason::kNotYet);
  EXPECT_EQ(f.update(9.0, at(g, 0.0), g, true), FinishReason::kNotYet);
  std::vector<protocol::AgentState> none = at(g, 0.0, protocol::kAgentDown);
  none[0].flags = protocol::kAgentAbnormal;
  FinishCondition e(FinishParams{60.0, 0.5, 2.0});
  EXPECT_EQ(e.update(1.0, none, g, false), FinishReason::kNotYet);
  EXPECT_EQ(e.update(9.0, none, g, false), FinishReason::kNotYet);
}

}  // namespace
}  // namespace flip::sim_world
