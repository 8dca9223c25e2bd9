// Tests for Umeyama and RANSAC Sim(3) registration on seeded synthetic data.
#include "flip/planning/sim3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace flip::planning {
namespace {

Sim3 randomSim3(std::mt19937_64& rng, double min_scale = 0.5, double max_scale = 2.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> scale(min_scale, max_scale);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  Sim3 t;
  t.scale = scale(rng);
  t.rotation = q.toRotationMatrix();
  t.translation = 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return t;
}

Eigen::Matrix3Xd randomCloud(std::mt19937_64& rng, int n, double extent = 5.0) {
  std::uniform_real_distribution<double> u(-extent, extent);
  Eigen::Matrix3Xd x(3, n);
  for (int j = 0; j < n; ++j) x.col(j) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return x;
}

double rotationErrorRad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

void expectSim3Near(const Sim3& expected, const Sim3& actual, double tol) {
  EXPECT_NEAR(expected.scale, actual.scale, tol);
  EXPECT_LT(rotationErrorRad(expected.rotation, actual.rotation), tol);
  EXPECT_LT((expected.translation - actual.translation).norm(), 10.0 * tol);
  EXPECT_NEAR(actual.rotation.determinant(), 1.0, 1e-9);
}

TEST(UmeyamaTest, RecoversRandomSim3ExactlyFromNoiseFreeData) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Sim3 truth = randomSim3(rng);
    const Eigen::Matrix3Xd x = randomCloud(rng, 3 + trial);
    const UmeyamaResult r = umeyama(x, truth.apply(x));
    ASSERT_EQ(r.status, Sim3Status::kOk) << toString(r.status);
    expectSim3Near(truth, r.transform, 1e-9);
  }
}

TEST(UmeyamaTest, RecoversSim3FromPlanarCloud) {
  std::mt19937_64 rng(11);
  Eigen::Matrix3Xd x = randomCloud(rng, 12);
  x.row(2).setConstant(1.5);  // every point at one altitude: rank-2 covariance
  const Sim3 truth = randomSim3(rng);
  const UmeyamaResult r = umeyama(x, truth.apply(x));
  ASSERT_EQ(r.status, Sim3Status::kOk);
  expectSim3Near(truth, r.transform, 1e-9);
}

TEST(UmeyamaTest, ReturnsProperRotationForThreePointSamples) {
  // Three points: the centred cross-covariance has rank 2 and det(Sxy) = 0, so a det(Sxy) < 0
  // reflection test never fires; det(U) det(V) must pick the proper rotation.
  std::mt19937_64 rng(13);
  int reflection_prone = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Sim3 truth = randomSim3(rng);
    const Eigen::Matrix3Xd x = randomCloud(rng, 3);
    const Eigen::Matrix3Xd y = truth.apply(x);
    Eigen::Matrix3Xd xc = x.colwise() - x.rowwise().mean();
    Eigen::Matrix3Xd yc = y.colwise() - y.rowwise().mean();
    const Eigen::Matrix3d sxy = yc * xc.transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sxy, Eigen::ComputeFullU | Eigen::ComputeFullV);
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) ++reflection_prone;
    const UmeyamaResult r = umeyama(x, y);
    ASSERT_EQ(r.status, Sim3Status::kOk);
    expectSim3Near(truth, r.transform, 1e-8);
  }
  EXPECT_GT(reflection_prone, 0) << "the data never exercised the reflection correction";
}

TEST(UmeyamaTest, MirroredDataYieldsProperRotationNotReflection) {
  std::mt19937_64 rng(17);
  const Eigen::Matrix3Xd x = randomCloud(rng, 10);
  Eigen::Matrix3Xd y = x;
  y.row(0) *= -1.0;  // a mirror image: the unconstrained optimum would be a reflection
  const UmeyamaResult r = umeyama(x, y);
  ASSERT_EQ(r.status, Sim3Status::kOk);
  EXPECT_NEAR(r.transform.rotation.determinant(), 1.0, 1e-9);
  EXPECT_GT(r.transform.scale, 0.0);
}

TEST(UmeyamaTest, WithoutScaleKeepsUnitScale) {
  std::mt19937_64 rng(19);
  Sim3 truth = randomSim3(rng);
  truth.scale = 1.0;
  const Eigen::Matrix3Xd x = randomCloud(rng, 8);
  const UmeyamaResult r = umeyama(x, truth.apply(x), false);
  ASSERT_EQ(r.status, Sim3Status::kOk);
  EXPECT_EQ(r.transform.scale, 1.0);
  expectSim3Near(truth, r.transform, 1e-9);
}

TEST(UmeyamaTest, FlagsCoincidentAndCollinearPoints) {
  Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 5);
  Eigen::Matrix3Xd spread(3, 5);
  spread << 0, 1, 2, 0, 1, 0, 0, 1, 1, 2, 0, 3, 0, 1, 1;
  const UmeyamaResult coincident = umeyama(same, spread);
  EXPECT_EQ(coincident.status, Sim3Status::kDegenerate);
  EXPECT_TRUE((coincident.transform.apply(same).col(0) - spread.rowwise().mean()).norm() < 1e-12);

  Eigen::Matrix3Xd line(3, 5);
  for (int j = 0; j < 5; ++j) line.col(j) = Eigen::Vector3d(1.0, 2.0, 3.0) * j;
  EXPECT_EQ(umeyama(line, spread).status, Sim3Status::kDegenerate);
  EXPECT_EQ(umeyama(spread, line).status, Sim3Status::kDegenerate);
  EXPECT_EQ(umeyama(line, line).status, Sim3Status::kDegenerate);
}

TEST(UmeyamaTest, RejectsBadSizesAndNonFiniteInput) {
  std::mt19937_64 rng(23);
  const Eigen::Matrix3Xd x = randomCloud(rng, 5);
  // Arguments are concrete Matrix3Xd: an Eigen block expression would pick Eigen::umeyama by ADL.
  const Eigen::Matrix3Xd two = x.leftCols(2);
  const Eigen::Matrix3Xd four = x.leftCols(4);
  EXPECT_EQ(umeyama(two, two).status, Sim3Status::kTooFewPoints);
  EXPECT_EQ(umeyama(x, four).status, Sim3Status::kSizeMismatch);
  Eigen::Matrix3Xd bad = x;
  bad(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(umeyama(bad, x).status, Sim3Status::kNonFinite);
  bad(1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(umeyama(x, bad).status, Sim3Status::kNonFinite);
}

}  // namespace
}  // namespace flip::planning
