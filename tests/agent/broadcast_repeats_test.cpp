// agent::BroadcastRepeats and isUrgentChange: which plans are repeated, and when.
#include "flip/agent/broadcast_repeats.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

// 2 s in one piece from x = 0 at `speed` m/s along x, starting at absolute time 10.
planning::Trajectory movingX(double speed) {
  planning::Coefficients c = planning::Coefficients::Zero(6, 3);
  c(1, 0) = speed;
  return planning::Trajectory(10.0, Eigen::VectorXd::Constant(1, 2.0), c);
}

TEST(BroadcastRepeatsTest, APlanThatBreaksOffFromThePreviousOneIsUrgent) {
  // Stopping (0 m/s) instead of flying on at 1 m/s: 0.5 m apart after 0.5 s, 2 m after 2 s.
  EXPECT_TRUE(isUrgentChange(movingX(1.0), movingX(0.0), 10.0, 3.0, 0.3));
  EXPECT_FALSE(isUrgentChange(movingX(1.0), movingX(0.0), 10.0, 0.25, 0.3));  // window too short
  EXPECT_FALSE(isUrgentChange(movingX(1.0), movingX(1.05), 10.0, 3.0, 0.3));  // 0.1 m at most
  EXPECT_FALSE(isUrgentChange(planning::Trajectory(), movingX(1.0), 10.0, 3.0, 0.3));
}

TEST(BroadcastRepeatsTest, AnUrgentPublicationIsRepeatedCountTimesAnIntervalApart) {
  BroadcastRepeats r(3, 0.1);
  r.published(5.0, false);
  EXPECT_FALSE(r.due(5.5));  // ordinary plans are sent once
  r.published(6.0, true);
  EXPECT_FALSE(r.due(6.05));
  int sent = 0;
  for (double t = 6.0; t < 7.0; t += 0.02) {
    if (r.due(t)) {
      r.repeated(t);
      ++sent;
    }
  }
  EXPECT_EQ(sent, 3);
  EXPECT_EQ(r.left(), 0);
}

TEST(BroadcastRepeatsTest, AnOrdinaryPlanKeepsTheRepeatsRunningAndAnUrgentOneRearmsThem) {
  BroadcastRepeats r(2, 0.1);
  r.published(1.0, true);
  r.repeated(1.1);
  r.published(1.15, false);  // the newest sample rides on the remaining repeat
  EXPECT_EQ(r.left(), 1);
  EXPECT_TRUE(r.due(1.2));
  r.published(1.2, true);
  EXPECT_EQ(r.left(), 2);
  EXPECT_FALSE(r.due(1.25));
  BroadcastRepeats off(0, 0.1);
  off.published(1.0, true);
  EXPECT_FALSE(off.due(5.0));
}

}  // namespace
}  // namespace flip::agent
