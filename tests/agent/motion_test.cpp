#include "flip/agent/motion.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

planning::Trajectory curved(double t0) {
  planning::Coefficients c = planning::Coefficients::Zero(12, 3);
  c.row(0) << 0, 0, 1;
  c.row(1) << 1, 0.5, 0;
  c.row(2) << 0.2, -0.1, 0.05;
  c.row(3) << 0.01, 0.02, 0;
  // Second piece continues from the first's end state (not needed for slicing correctness).
  c.row(6) << 1.2, 0.5, 1.05;
  c.row(7) << 1.3, 0.4, 0.1;
  Eigen::VectorXd T(2);
  T << 1.0, 2.0;
  return planning::Trajectory(t0, T, c);
}

TEST(MotionTest, SpliceKeepsTheLeadSegmentExactly) {
  const planning::Trajectory old = curved(5.0);
  const planning::Trajectory next = hoverTrajectory(old.positionAt(5.95), 5.95, 3.0);
  const planning::Trajectory spliced = spliceLead(old, 5.75, 5.95, next);
  ASSERT_EQ(spliced.check(), planning::TrajectoryCheck::kOk);
  EXPECT_DOUBLE_EQ(spliced.startTime(), 5.75);
  for (double t = 5.75; t <= 5.95; t += 0.01) {
    EXPECT_LT((spliced.positionAt(t) - old.positionAt(t)).norm(), 1e-12) << t;
    EXPECT_LT((spliced.velocityAt(t) - old.velocityAt(t)).norm(), 1e-12) << t;
  }
  EXPECT_LT((spliced.positionAt(7.0) - next.positionAt(7.0)).norm(), 1e-12);
}

TEST(MotionTest, SpliceAcrossAPieceBoundary) {
  const planning::Trajectory old = curved(5.0);
  const planning::Trajectory next = hoverTrajectory(Eigen::Vector3d(9, 9, 9), 6.1, 2.0);
  const planning::Trajectory spliced = spliceLead(old, 5.9, 6.1, next);
  ASSERT_EQ(spliced.pieceCount(), 3);
  for (double t = 5.9; t <= 6.09; t += 0.01) {
    EXPECT_LT((spliced.positionAt(t) - old.positionAt(t)).norm(), 1e-12) << t;
  }
}

TEST(MotionTest, SpliceHoldsAfterTheOldTrajectoryEnded) {
  const planning::Trajectory old = hoverTrajectory(Eigen::Vector3d(1, 2, 3), 0.0, 1.0);
  const planning::Trajectory next = hoverTrajectory(Eigen::Vector3d(1, 2, 3), 5.1, 1.0);
  const planning::Trajectory spliced = spliceLead(old, 5.0, 5.1, next);
  EXPECT_DOUBLE_EQ(spliced.startTime(), 5.0);
  EXPECT_LT((spliced.positionAt(5.05) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(MotionTest, NoSpliceWithoutALead) {
  const planning::Trajectory old = curved(0.0);
  const planning::Trajectory next = hoverTrajectory(Eigen::Vector3d(1, 2, 3), 0.5, 1.0);
  EXPECT_DOUBLE_EQ(spliceLead(old, 0.5, 0.5, next).startTime(), 0.5);
}

TEST(MotionTest, RestToRestEndsAtTheTargetAtRest) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s.col(0) << 0, 0, 1;
  s.col(1) << 1, 0, 0;
  const planning::Trajectory t = restToRestTrajectory(s, Eigen::Vector3d(3, 1, 1), 1.0, 2.0, 10.0);
  ASSERT_EQ(t.check(), planning::TrajectoryCheck::kOk);
  EXPECT_LT((t.positionAt(2.0) - s.col(0)).norm(), 1e-9);
  EXPECT_LT((t.velocityAt(2.0) - s.col(1)).norm(), 1e-9);
  EXPECT_LT((t.positionAt(11.0) - Eigen::Vector3d(3, 1, 1)).norm(), 1e-9);
  EXPECT_LT(t.velocityAt(11.0).norm(), 1e-9);
  EXPECT_NEAR(t.endTime(), 12.0, 1e-9);
}

TEST(MotionTest, WanderTargetsStayInTheDiscAndAreSeeded) {
  const Eigen::Vector3d c(1, 2, 3);
  for (std::uint64_t k = 0; k < 50; ++k) {
    const Eigen::Vector3d p = wanderTarget(c, 2.0, 7, k);
    EXPECT_LE((p - c).norm(), 2.0 + 1e-12);
    EXPECT_DOUBLE_EQ(p.z(), 3.0);
    EXPECT_TRUE(p.isApprox(wanderTarget(c, 2.0, 7, k)));
  }
  EXPECT_FALSE(wanderTarget(c, 2.0, 7, 0).isApprox(wanderTarget(c, 2.0, 8, 0)));
}

}  // namespace
}  // namespace flip::agent
