#include "flip/report/replay.hpp"

#include "flip/protocol/messages.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flip::report {
namespace {

Eigen::Matrix3Xd square() {
  Eigen::Matrix3Xd d(3, 4);
  d << 0, 2, 2, 0,  //
      0, 0, 2, 2,   //
      0, 0, 0, 1;
  return d;
}

// The formation scaled by 1.5, turned 90 degrees about z and moved.
Eigen::Matrix3Xd flown(const Eigen::Matrix3Xd& d) {
  Eigen::Matrix3d r;
  r << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return ((1.5 * r * d).colwise() + Eigen::Vector3d(10, -3, 2)).eval();
}

std::vector<PositionFrame> frames(int count) {
  std::vector<PositionFrame> out;
  for (int f = 0; f < count; ++f) out.push_back({0.1 * f, flown(square()), {0, 0, 0, 0}});
  return out;
}

TEST(ReplayTest, TheGhostOfAFormationFlownExactlySitsOnTheAgents) {
  const DesiredTimeline desired{{0.0}, {square()}};
  const ReplayFrames r = buildReplayFrames(frames(3), desired);
  ASSERT_EQ(r.t.size(), 3u);
  ASSERT_EQ(r.ghost.size(), 3u * 4 * 3);
  for (std::size_t i = 0; i < r.ghost.size(); ++i) EXPECT_NEAR(r.ghost[i], r.positions[i], 1e-4);
}

TEST(ReplayTest, AnAbnormalAgentIsLeftOutOfTheAlignment) {
  std::vector<PositionFrame> f = frames(1);
  f[0].positions.col(3) += Eigen::Vector3d(30, 0, 0);  // far off: a drifting agent
  f[0].flags[3] = protocol::kAgentAbnormal;
  // Four points are needed for a fit on three normal agents plus the excluded one.
  const ReplayFrames r = buildReplayFrames(f, {{0.0}, {square()}});
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r.ghost[static_cast<std::size_t>(3 * i + k)], f[0].positions(k, i), 1e-4);
    }
  }
  // The ghost of its slot is where it should be, not where it is.
  const Eigen::Vector3d expected = flown(square()).col(3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.ghost[9 + k], expected[k], 1e-4);
  EXPECT_EQ(r.flags[3], protocol::kAgentAbnormal);
}

TEST(ReplayTest, NoFormationOrTooFewAgentsGivesNaNGhostsAndAbsentAgentsStayNaN) {
  std::vector<PositionFrame> f = frames(2);
  f[1].positions.col(0).setConstant(std::nan(""));
  f[1].positions.col(1).setConstant(std::nan(""));
  const ReplayFrames none = buildReplayFrames(f, {});
  EXPECT_TRUE(std::isnan(none.ghost[0]));
  const ReplayFrames two_left = buildReplayFrames(f, {{0.0}, {square()}});
  EXPECT_FALSE(std::isnan(two_left.ghost[0]));      // frame 0: all four
  EXPECT_TRUE(std::isnan(two_left.ghost[12 + 6]));  // frame 1: two agents, no Sim(3)
  EXPECT_TRUE(std::isnan(two_left.positions[12]));
}

TEST(ReplayTest, TheFormationChangesAtItsTime) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 1;
  const DesiredTimeline desired{{-1e300, 5.0}, {square(), line}};
  EXPECT_EQ(desired.at(4.9), &desired.formations[0]);
  EXPECT_EQ(desired.at(5.0), &desired.formations[1]);
  EXPECT_EQ(DesiredTimeline{}.at(0.0), nullptr);
}

TEST(ReplayTest, LongRunsAreThinnedToTheBudgetKeepingTheLastFrame) {
  const ReplayFrames r = buildReplayFrames(frames(1001), {{0.0}, {square()}}, 4 * 100);
  EXPECT_EQ(r.stride, 11u);  // ceil(1001 / 100)
  EXPECT_LE(r.t.size(), 101u);
  EXPECT_NEAR(r.t.back(), 100.0, 1e-9);
  EXPECT_EQ(r.positions.size(), r.t.size() * 12);
  EXPECT_EQ(r.flags.size(), r.t.size() * 4);
}

}  // namespace
}  // namespace flip::report
