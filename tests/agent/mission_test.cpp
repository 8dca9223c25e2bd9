// agent::Mission: the world's commands shape the agent's task; commands for others are ignored.
#include "flip/agent/mission.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

using protocol::Command;
using protocol::CommandKind;

Eigen::Matrix3Xd line3() {
  Eigen::Matrix3Xd d(3, 3);
  d << -1, 0, 1, 0, 0, 0, 0, 0, 0;
  return d;
}

Command command(CommandKind kind, uint32_t target = protocol::kNoAgent) {
  Command c;
  c.kind = kind;
  c.target = target;
  return c;
}

TEST(MissionTest, StartsAndStopsOnCommandAndTheClockStartsItToo) {
  Mission m(1, line3(), Eigen::Vector3d(10, 0, 2));
  EXPECT_FALSE(m.started());
  EXPECT_TRUE(m.apply(command(CommandKind::kStart), Eigen::Vector3d::Zero()));
  EXPECT_TRUE(m.started());
  Mission n(1, line3(), Eigen::Vector3d(10, 0, 2));
  n.start();
  EXPECT_TRUE(n.started());
  EXPECT_FALSE(n.stopped());
  EXPECT_TRUE(n.apply(command(CommandKind::kStop), Eigen::Vector3d::Zero()));
  EXPECT_TRUE(n.stopped());
}

TEST(MissionTest, TheGoalIsTheOwnSlotAtTheGoalCentreAndFollowsGoalAndFormationChanges) {
  Mission m(2, line3(), Eigen::Vector3d(10, 0, 2));
  EXPECT_EQ(m.goal(), Eigen::Vector3d(11, 0, 2));
  Command goal = command(CommandKind::kGoalChange);
  goal.goal = Eigen::Vector3d(-5, 3, 1);
  EXPECT_TRUE(m.apply(goal, Eigen::Vector3d::Zero()));
  EXPECT_EQ(m.goal(), Eigen::Vector3d(-4, 3, 1));
  Command shape = command(CommandKind::kFormationChange);
  shape.formation = {{0, -2, 0}, {0, 0, 0}, {0, 2, 0}};
  EXPECT_TRUE(m.apply(shape, Eigen::Vector3d::Zero()));
  EXPECT_EQ(m.goal(), Eigen::Vector3d(-5, 5, 1));
  EXPECT_EQ(m.desired().col(0), Eigen::Vector3d(0, -2, 0));
}

TEST(MissionTest, AFormationWithTheWrongNumberOfPointsChangesNothing) {
  Mission m(0, line3(), Eigen::Vector3d::Zero());
  Command shape = command(CommandKind::kFormationChange);
  shape.formation = {{0, 1, 0}};
  EXPECT_FALSE(m.apply(shape, Eigen::Vector3d::Zero()));
  EXPECT_EQ(m.desired(), line3());
}

TEST(MissionTest, CommandsForAnotherAgentAreIgnored) {
  Mission m(0, line3(), Eigen::Vector3d::Zero());
  Command fault = command(CommandKind::kFault, 1);
  fault.fault.kind = protocol::FaultKind::kHover;
  EXPECT_FALSE(m.apply(fault, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(m.fault().active());
  EXPECT_FALSE(m.apply(command(CommandKind::kStop, 2), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(m.stopped());
}

TEST(MissionTest, AFaultCommandAssignsEveryKindWithItsParameters) {
  // Silent and wander arrive by command alone: the agent reads no fault from the scenario.
  Mission m(0, line3(), Eigen::Vector3d::Zero());
  Command silent = command(CommandKind::kFault, 0);
  silent.sim_time = 4.0;
  silent.fault.kind = protocol::FaultKind::kSilent;
  silent.fault.duration_s = 2.0;
  EXPECT_TRUE(m.apply(silent, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(m.fault().publishes());
  EXPECT_FALSE(m.fault().expire(5.9));
  EXPECT_TRUE(m.fault().expire(6.0));
  EXPECT_TRUE(m.fault().publishes());

  Command wander = command(CommandKind::kFault, 0);
  wander.sim_time = 7.0;
  wander.fault.kind = protocol::FaultKind::kWander;
  wander.fault.wander_radius_m = 1.5;
  wander.fault.wander_speed_mps = 0.4;
  wander.fault.wander_seed = 5;
  const Eigen::Vector3d here(3, 4, 2);
  EXPECT_TRUE(m.apply(wander, here));
  Eigen::Matrix3d state = Eigen::Matrix3d::Zero();
  state.col(0) = here;
  const auto hop = m.fault().motion(state, 7.0, 10.0);
  ASSERT_TRUE(hop.has_value());
  const Eigen::Vector3d target = hop->positionAt(hop->endTime());
  EXPECT_LE((target - here).norm(), 1.5 + 1e-9);
  EXPECT_GT((target - here).norm(), 1e-6);  // a wander, not a hover
}

}  // namespace
}  // namespace flip::agent
