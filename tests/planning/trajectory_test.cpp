#include "flip/planning/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace flip::planning {
namespace {

Trajectory lineTrajectory() {
  // Two pieces of 1 s: x = t on the first, x = 1 + 2t on the second (velocity jump is fine here).
  Eigen::VectorXd T(2);
  T << 1.0, 1.0;
  Coefficients c = Coefficients::Zero(12, 3);
  c(1, 0) = 1.0;
  c(6, 0) = 1.0;
  c(7, 0) = 2.0;
  return Trajectory(10.0, T, c);
}

TEST(TrajectoryTest, EvaluatesAscendingPowersPerPiece) {
  const Trajectory traj = lineTrajectory();
  EXPECT_DOUBLE_EQ(traj.duration(), 2.0);
  EXPECT_DOUBLE_EQ(traj.endTime(), 12.0);
  EXPECT_NEAR(traj.position(0.5).x(), 0.5, 1e-12);
  EXPECT_NEAR(traj.position(1.5).x(), 2.0, 1e-12);
  EXPECT_NEAR(traj.velocity(1.5).x(), 2.0, 1e-12);
  EXPECT_NEAR(traj.positionAt(11.5).x(), 2.0, 1e-12);
}

TEST(TrajectoryTest, ClampsOutsideItsSpan) {
  const Trajectory traj = lineTrajectory();
  EXPECT_NEAR(traj.position(-1.0).x(), 0.0, 1e-12);
  EXPECT_NEAR(traj.position(5.0).x(), 3.0, 1e-12);
  EXPECT_NEAR(traj.position(std::numeric_limits<double>::quiet_NaN()).x(), 0.0, 1e-12);
}

TEST(TrajectoryTest, BasisRowMatchesDerivativeOfPowers) {
  const double t = 0.7;
  const auto d2 = basisRow(t, 2);
  EXPECT_DOUBLE_EQ(d2[0], 0.0);
  EXPECT_DOUBLE_EQ(d2[1], 0.0);
  EXPECT_DOUBLE_EQ(d2[2], 2.0);
  EXPECT_NEAR(d2[5], 20.0 * std::pow(t, 3), 1e-12);
}

TEST(TrajectoryTest, CheckRejectsBadData) {
  Trajectory ok = lineTrajectory();
  EXPECT_EQ(ok.check(), TrajectoryCheck::kOk);
  EXPECT_EQ(Trajectory().check(), TrajectoryCheck::kNoPieces);

  Coefficients c = Coefficients::Zero(11, 3);
  EXPECT_EQ(Trajectory(0.0, Eigen::VectorXd::Ones(2), c).check(), TrajectoryCheck::kSizeMismatch);

  Coefficients nan = Coefficients::Zero(12, 3);
  nan(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Trajectory(0.0, Eigen::VectorXd::Ones(2), nan).check(), TrajectoryCheck::kNonFinite);

  Eigen::VectorXd negative(2);
  negative << 1.0, -1.0;
  EXPECT_EQ(Trajectory(0.0, negative, Coefficients::Zero(12, 3)).check(),
            TrajectoryCheck::kBadDuration);
}

}  // namespace
}  // namespace flip::planning
