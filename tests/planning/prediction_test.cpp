#include "flip/planning/prediction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flip::planning {
namespace {

// One 1 s piece moving at 2 m/s along x, starting at absolute time 5.
Trajectory movingX() {
  Coefficients c = Coefficients::Zero(6, 3);
  c(1, 0) = 2.0;
  return Trajectory(5.0, Eigen::VectorXd::Ones(1), c);
}

TEST(PredictionTest, SamplesInsideTheTrajectory) {
  const auto p = predictPosition(movingX(), 5.5);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 1.0, 1e-12);
  EXPECT_NEAR(predictVelocity(movingX(), 5.5).x(), 2.0, 1e-12);
}

TEST(PredictionTest, HoldsAtTheEndAndAtTheStartWithZeroVelocity) {
  // Past its end an agent is where its trajectory left it, at rest: position and velocity agree.
  EXPECT_NEAR(predictPosition(movingX(), 6.25)->x(), 2.0, 1e-12);
  EXPECT_NEAR(predictPosition(movingX(), 60.0)->x(), 2.0, 1e-12);
  EXPECT_EQ(predictVelocity(movingX(), 6.25), Eigen::Vector3d::Zero());
  EXPECT_NEAR(predictPosition(movingX(), 4.0)->x(), 0.0, 1e-12);
  EXPECT_EQ(predictVelocity(movingX(), 4.0), Eigen::Vector3d::Zero());
  EXPECT_FALSE(predictPosition(movingX(), std::nan("")).has_value());
}

TEST(PredictionTest, AStaleNeighbourIsOwedAMarginGrowingWithItsAgeUpToTheCap) {
  PredictionRule rule;
  rule.stale_margin_after_s = 3.0;
  rule.stale_margin_rate_mps = 0.2;
  rule.stale_margin_max_m = 0.6;
  EXPECT_EQ(staleMargin(movingX(), 7.9, rule), 0.0);  // started 2.9 s ago
  EXPECT_NEAR(staleMargin(movingX(), 9.0, rule), 0.2, 1e-12);
  EXPECT_NEAR(staleMargin(movingX(), 10.0, rule), 0.4, 1e-12);
  EXPECT_NEAR(staleMargin(movingX(), 100.0, rule), 0.6, 1e-12);
  EXPECT_NEAR(staleMargin(Trajectory(), 5.0, rule), 0.6, 1e-12);
}

TEST(PredictionTest, JudgesFreshnessAtThePlanningTime) {
  PredictionRule rule;
  rule.max_age_s = 3.0;
  EXPECT_TRUE(isFresh(movingX(), 7.9, rule));
  EXPECT_FALSE(isFresh(movingX(), 8.1, rule));
  EXPECT_FALSE(isFresh(Trajectory(), 5.0, rule));
  // Any trajectory is predicted over the whole horizon, however far ahead.
  EXPECT_TRUE(predictPosition(movingX(), 20.0).has_value());
  EXPECT_FALSE(predictPosition(Trajectory(), 5.0).has_value());
}

// A standstill at x = x0 from absolute time 5 for 1 s.
Trajectory standingAt(double x0) {
  Coefficients c = Coefficients::Zero(6, 3);
  c(0, 0) = x0;
  return Trajectory(5.0, Eigen::VectorXd::Ones(1), c);
}

TEST(PredictionTest, DivergenceIsTheLargestGapBetweenTwoPlansOverTheWindow) {
  // movingX() reaches x = 2 at t = 6 and holds; a stop at x = 0 is 2 m away from then on.
  EXPECT_NEAR(maxDivergence(movingX(), standingAt(0.0), 5.0, 8.0, 0.1), 2.0, 1e-9);
  EXPECT_NEAR(maxDivergence(movingX(), standingAt(0.0), 5.0, 5.5, 0.1), 1.0, 1e-9);  // t1 sampled
  EXPECT_NEAR(maxDivergence(movingX(), movingX(), 5.0, 8.0, 0.1), 0.0, 1e-12);
  EXPECT_EQ(maxDivergence(movingX(), standingAt(0.0), 6.0, 5.0, 0.1), 0.0);
  EXPECT_TRUE(std::isinf(maxDivergence(Trajectory(), movingX(), 5.0, 8.0, 0.1)));
  EXPECT_TRUE(std::isinf(maxDivergence(movingX(), movingX(), 5.0, 8.0, 0.0)));
}

TEST(PredictionTest, FindsTheFirstTimeTwoAgentsComeTooClose) {
  // An agent moving at 2 m/s from x = 0 towards one standing at x = 1.5 is within 0.45 m once
  // x > 1.05, i.e. after t = 5.525: the first sample of a 0.1 s grid is 5.6.
  const auto t = firstCloserThan(movingX(), standingAt(1.5), 5.0, 8.0, 0.1, 0.45);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 5.6, 1e-9);
  EXPECT_FALSE(firstCloserThan(movingX(), standingAt(1.5), 5.0, 5.5, 0.1, 0.45).has_value());
  EXPECT_FALSE(firstCloserThan(movingX(), standingAt(4.0), 5.0, 8.0, 0.1, 0.45).has_value());
  EXPECT_FALSE(firstCloserThan(Trajectory(), standingAt(1.5), 5.0, 8.0, 0.1, 0.45).has_value());
}

}  // namespace
}  // namespace flip::planning
