#include "flip/planning/prediction.hpp"

#include <gtest/gtest.h>

namespace flip::planning {
namespace {

// One 1 s piece moving at 2 m/s along x, starting at absolute time 5.
Trajectory movingX() {
  Coefficients c = Coefficients::Zero(6, 3);
  c(1, 0) = 2.0;
  return Trajectory(5.0, Eigen::VectorXd::Ones(1), c);
}

TEST(PredictionTest, SamplesInsideTheTrajectory) {
  const auto p = predictPosition(movingX(), 5.5, PredictionRule{});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 1.0, 1e-12);
}

TEST(PredictionTest, ExtrapolatesThenHolds) {
  PredictionRule rule;
  rule.max_extrapolation_s = 0.5;
  EXPECT_NEAR(predictPosition(movingX(), 6.25, rule)->x(), 2.5, 1e-12);
  EXPECT_NEAR(predictPosition(movingX(), 7.0, rule)->x(), 3.0, 1e-12);
  EXPECT_NEAR(predictVelocity(movingX(), 6.25, rule).x(), 2.0, 1e-12);
  EXPECT_NEAR(predictVelocity(movingX(), 7.0, rule).x(), 0.0, 1e-12);
}

TEST(PredictionTest, JudgesFreshnessAtThePlanningTime) {
  PredictionRule rule;
  rule.max_age_s = 3.0;
  EXPECT_TRUE(isFresh(movingX(), 7.9, rule));
  EXPECT_FALSE(isFresh(movingX(), 8.1, rule));
  EXPECT_FALSE(isFresh(Trajectory(), 5.0, rule));
  // A fresh trajectory is predicted over the whole horizon, however far ahead.
  EXPECT_TRUE(predictPosition(movingX(), 20.0, rule).has_value());
  EXPECT_FALSE(predictPosition(Trajectory(), 5.0, rule).has_value());
}

}  // namespace
}  // namespace flip::planning
