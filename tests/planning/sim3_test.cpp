// Tests for Umeyama and RANSAC Sim(3) registration on seeded synthetic data.
#include "flip/planning/sim3.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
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
  std::mt19937_64 rng = flip_test::seededRng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Sim3 truth = randomSim3(rng);
    const Eigen::Matrix3Xd x = randomCloud(rng, 3 + trial);
    const UmeyamaResult r = umeyama(x, truth.apply(x));
    ASSERT_EQ(r.status, Sim3Status::kOk) << toString(r.status);
    expectSim3Near(truth, r.transform, 1e-9);
  }
}

TEST(UmeyamaTest, RecoversSim3FromPlanarCloud) {
  std::mt19937_64 rng = flip_test::seededRng(11);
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
  std::mt19937_64 rng = flip_test::seededRng(13);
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
  std::mt19937_64 rng = flip_test::seededRng(17);
  const Eigen::Matrix3Xd x = randomCloud(rng, 10);
  Eigen::Matrix3Xd y = x;
  y.row(0) *= -1.0;  // a mirror image: the unconstrained optimum would be a reflection
  const UmeyamaResult r = umeyama(x, y);
  ASSERT_EQ(r.status, Sim3Status::kOk);
  EXPECT_NEAR(r.transform.rotation.determinant(), 1.0, 1e-9);
  EXPECT_GT(r.transform.scale, 0.0);
}

TEST(UmeyamaTest, WithoutScaleKeepsUnitScale) {
  std::mt19937_64 rng = flip_test::seededRng(19);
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
  std::mt19937_64 rng = flip_test::seededRng(23);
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

TEST(UmeyamaTest, ThreePointSolverMatchesTheGeneralSolver) {
  // Exact, slightly noisy, very noisy and mirrored triangles (the unconstrained optimum of a
  // mirrored one is a reflection): the closed form must agree with the SVD solution.
  std::mt19937_64 rng = flip_test::seededRng(53);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const Sim3 truth = randomSim3(rng);
    const Eigen::Matrix3d x = randomCloud(rng, 3);
    Eigen::Matrix3d y = truth.apply(Eigen::Matrix3Xd(x));
    const double sigma = std::array<double, 4>{0.0, 0.01, 3.0, 0.0}[trial % 4];
    for (int k = 0; k < 9; ++k) y.data()[k] += sigma * noise(rng);
    if (trial % 4 == 3) y.row(0) *= -1.0;
    const UmeyamaResult general = umeyama(Eigen::Matrix3Xd(x), Eigen::Matrix3Xd(y));
    const UmeyamaResult minimal = umeyamaThreePoints(x, y);
    ASSERT_EQ(general.status, Sim3Status::kOk);
    ASSERT_EQ(minimal.status, Sim3Status::kOk);
    EXPECT_NEAR(minimal.transform.scale, general.transform.scale, 1e-9);
    EXPECT_LT(rotationErrorRad(minimal.transform.rotation, general.transform.rotation), 1e-8);
    EXPECT_LT((minimal.transform.translation - general.transform.translation).norm(), 1e-8);
    EXPECT_NEAR(minimal.transform.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(UmeyamaTest, ThreePointSolverRejectsCollinearAndNonFiniteTriangles) {
  Eigen::Matrix3d line;
  line << 0, 1, 2, 0, 2, 4, 0, 3, 6;
  Eigen::Matrix3d tri;
  tri << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  EXPECT_EQ(umeyamaThreePoints(line, tri).status, Sim3Status::kDegenerate);
  EXPECT_EQ(umeyamaThreePoints(tri, line).status, Sim3Status::kDegenerate);
  tri(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(umeyamaThreePoints(tri, tri).status, Sim3Status::kNonFinite);
}

// A registration problem with known truth: dst = truth(src) + noise, `outlier_ratio` of the
// columns moved 1..10 m away from where the truth puts them (gross outliers).
struct Problem {
  Sim3 truth;
  Eigen::Matrix3Xd src;
  Eigen::Matrix3Xd dst;
  std::set<int> true_inliers;
};

Problem makeProblem(std::uint64_t seed, int n, double outlier_ratio, double noise_m = 0.01) {
  std::mt19937_64 rng = flip_test::seededRng(seed);
  Problem p;
  p.truth = randomSim3(rng);
  p.src = randomCloud(rng, n);
  p.dst = p.truth.apply(p.src);
  std::normal_distribution<double> noise(0.0, noise_m);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> far(1.0, 10.0);
  std::vector<int> order(n);
  for (int j = 0; j < n; ++j) order[j] = j;
  std::shuffle(order.begin(), order.end(), rng);
  const int outliers = static_cast<int>(std::lround(outlier_ratio * n));
  for (int k = 0; k < n; ++k) {
    const int j = order[k];
    if (k < outliers) {
      const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      p.dst.col(j) += far(rng) * dir;
    } else {
      p.dst.col(j) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      p.true_inliers.insert(j);
    }
  }
  return p;
}

TEST(RobustSim3Test, LowersThePaperObjectiveAndResistsOutliers) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Problem p = makeProblem(200 + seed, 60, 0.1, 0.0);
    const UmeyamaResult ls = umeyama(p.src, p.dst);
    const UmeyamaResult l1 = robustSim3(p.src, p.dst);
    ASSERT_EQ(l1.status, Sim3Status::kOk);
    const auto objective = [&](const Sim3& t) {
      return (p.dst - t.apply(p.src)).colwise().norm().sum();
    };
    EXPECT_LE(objective(l1.transform), objective(ls.transform));
    const auto error = [&](const Sim3& t) {
      return (t.apply(p.src) - p.truth.apply(p.src)).colwise().norm().maxCoeff();
    };
    EXPECT_LT(error(l1.transform), 0.2 * error(ls.transform)) << "seed " << seed;
  }
  const Eigen::Matrix3Xd two = Eigen::Matrix3Xd::Zero(3, 2);
  EXPECT_EQ(robustSim3(two, two).status, Sim3Status::kTooFewPoints);
}

class RansacOutlierTest : public ::testing::TestWithParam<double> {};

TEST_P(RansacOutlierTest, RecoversKnownSim3AndExactlyTheTrueInliers) {
  const double ratio = GetParam();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Problem p = makeProblem(100 + seed, 100, ratio);
    Sim3RansacParams params;
    params.seed = seed;
    const Sim3Estimate e = ransacSim3(p.src, p.dst, params);
    ASSERT_EQ(e.status, Sim3Status::kOk) << "seed " << seed << ": " << toString(e.status);
    EXPECT_NEAR(e.transform.scale, p.truth.scale, 5e-3);
    EXPECT_LT(rotationErrorRad(e.transform.rotation, p.truth.rotation), 5e-3);
    // Compare where the estimate puts the formation, in metres.
    const double max_err =
        (e.transform.apply(p.src) - p.truth.apply(p.src)).colwise().norm().maxCoeff();
    EXPECT_LT(max_err, 0.03) << "seed " << seed;
    const std::set<int> found(e.inliers.begin(), e.inliers.end());
    EXPECT_EQ(found, p.true_inliers) << "seed " << seed;
    EXPECT_LT(e.iterations, params.max_iterations);
    EXPECT_GT(e.rms_inlier_residual_m, 0.0);
    EXPECT_LT(e.rms_inlier_residual_m, 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(OutlierRatios, RansacOutlierTest, ::testing::Values(0.0, 0.1, 0.3, 0.5));

TEST(RansacTest, StopsAfterOneHypothesisOnCleanData) {
  const Problem p = makeProblem(3, 50, 0.0, 0.0);
  const Sim3Estimate e = ransacSim3(p.src, p.dst, Sim3RansacParams{});
  ASSERT_EQ(e.status, Sim3Status::kOk);
  EXPECT_EQ(e.iterations, 1);
  EXPECT_EQ(static_cast<int>(e.inliers.size()), 50);
}

TEST(RansacTest, ScoresTheWarmStartFirst) {
  const Problem p = makeProblem(5, 200, 0.0, 0.0);
  Sim3RansacParams params;
  params.min_sample_area_ratio =
      1e9;  // every drawn sample is rejected: only the warm start can win
  const Sim3Estimate cold = ransacSim3(p.src, p.dst, params);
  EXPECT_EQ(cold.status, Sim3Status::kDegenerate);
  EXPECT_EQ(cold.degenerate_samples, params.max_iterations);
  const Sim3Estimate warm = ransacSim3(p.src, p.dst, params, &p.truth);
  ASSERT_EQ(warm.status, Sim3Status::kOk);
  EXPECT_EQ(warm.iterations, 1);
  EXPECT_EQ(warm.degenerate_samples, 0);
  EXPECT_LT(rotationErrorRad(warm.transform.rotation, p.truth.rotation), 1e-9);
}

TEST(RansacTest, RejectsSamplesThatAreCollinearAndStillFindsTheTransform) {
  // 90 % of the points on one line (collinear in both clouds), 10 % spread out: about 3 in 4
  // samples are degenerate and must be skipped.
  int degenerate = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    std::mt19937_64 rng = flip_test::seededRng(29 + seed);
    const int n = 60;
    Eigen::Matrix3Xd src = randomCloud(rng, n);
    std::uniform_real_distribution<double> along(-5.0, 5.0);
    for (int j = 0; j < 54; ++j) src.col(j) = Eigen::Vector3d(1.0, 0.5, -0.2) * along(rng);
    const Sim3 truth = randomSim3(rng);
    Sim3RansacParams params;
    params.seed = seed;
    const Sim3Estimate e = ransacSim3(src, truth.apply(src), params);
    ASSERT_EQ(e.status, Sim3Status::kOk);
    EXPECT_LT(rotationErrorRad(e.transform.rotation, truth.rotation), 1e-9);
    EXPECT_EQ(static_cast<int>(e.inliers.size()), n);
    degenerate += e.degenerate_samples;
  }
  EXPECT_GT(degenerate, 0);
}

TEST(RansacTest, ReportsDegenerateWhenOnlyTheCurrentCloudIsCollinear) {
  // A spread formation seen as a line: no 3-point sample determines a rotation.
  std::mt19937_64 rng = flip_test::seededRng(31);
  const Eigen::Matrix3Xd spread = randomCloud(rng, 20);
  Eigen::Matrix3Xd line(3, 20);
  for (int j = 0; j < 20; ++j) line.col(j) = Eigen::Vector3d(0.3, -1.0, 2.0) * (j - 10.0);
  Sim3RansacParams params;
  params.max_iterations = 200;
  const Sim3Estimate e = ransacSim3(spread, line, params);
  EXPECT_EQ(e.status, Sim3Status::kDegenerate);
  EXPECT_EQ(e.degenerate_samples, params.max_iterations);
  // A line formation seen as a spread cloud: its hypotheses exist but nothing agrees.
  EXPECT_EQ(ransacSim3(line, spread, params).status, Sim3Status::kNoConsensus);
  const Eigen::Matrix3Xd point = Eigen::Matrix3Xd::Constant(3, 20, 2.0);
  EXPECT_EQ(ransacSim3(spread, point, params).status, Sim3Status::kDegenerate);
}

TEST(RansacTest, RegistersALineFormationWithOutliersUpToTheRollAboutTheLine) {
  // A line of 16 agents, 3 of them elsewhere: the line's direction, its scale and the
  // translation are determined (2-point samples), the roll about the line is not.
  std::mt19937_64 rng = flip_test::seededRng(37);
  Eigen::Matrix3Xd src(3, 16);
  for (int j = 0; j < 16; ++j) src.col(j) = Eigen::Vector3d(1.5 * (j - 7.5), 0.0, 0.0);
  const Sim3 truth = randomSim3(rng);
  Eigen::Matrix3Xd dst = truth.apply(src);
  for (int j : {2, 9, 13}) dst.col(j) += Eigen::Vector3d(0.0, 3.0, -2.0);
  Sim3RansacParams params;
  const Sim3Estimate e = ransacSim3(src, dst, params);
  ASSERT_EQ(e.status, Sim3Status::kOk);
  EXPECT_EQ(e.inliers.size(), 13u);
  EXPECT_NEAR(e.transform.scale, truth.scale, 1e-9);
  for (int j = 0; j < 16; ++j) {
    if (j == 2 || j == 9 || j == 13) continue;
    EXPECT_LT((e.transform.apply(Eigen::Vector3d(src.col(j))) - dst.col(j)).norm(), 1e-9) << j;
  }
}

TEST(RansacTest, APlanarFormationKeepsItsWholeRotation) {
  // A flat formation (z = 0) determines the rotation completely: the estimate is the truth.
  std::mt19937_64 rng = flip_test::seededRng(41);
  Eigen::Matrix3Xd src = randomCloud(rng, 24);
  src.row(2).setZero();
  const Sim3 truth = randomSim3(rng);
  const Sim3Estimate e = ransacSim3(src, truth.apply(src), Sim3RansacParams{});
  ASSERT_EQ(e.status, Sim3Status::kOk);
  EXPECT_LT(rotationErrorRad(e.transform.rotation, truth.rotation), 1e-9);
  EXPECT_NEAR(e.transform.scale, truth.scale, 1e-9);
}

TEST(RansacTest, TheDegeneracyTestScalesWithTheFormation) {
  // The same formation at a millimetre and at a kilometre scale registers the same way: the
  // sample test is relative to each cloud's spread, not an absolute 1e-3 m or 1e-4 m^2.
  for (double size : {1e-3, 1.0, 1e3}) {
    std::mt19937_64 rng = flip_test::seededRng(43);
    const Eigen::Matrix3Xd src = size * randomCloud(rng, 30, 1.0);
    Sim3 truth = randomSim3(rng);
    truth.translation *= size;
    Sim3RansacParams params;
    params.inlier_threshold_m = 1e-3 * size;
    const Sim3Estimate e = ransacSim3(src, truth.apply(src), params);
    ASSERT_EQ(e.status, Sim3Status::kOk) << size;
    EXPECT_EQ(e.degenerate_samples, 0) << size;
    EXPECT_EQ(e.inliers.size(), 30u) << size;
  }
}

TEST(RansacTest, TheDefaultConsensusNeedsMoreThanTheSampleItself) {
  // Any 3 points fit some Sim(3) exactly; with nothing else agreeing that is no consensus.
  std::mt19937_64 rng = flip_test::seededRng(47);
  const Eigen::Matrix3Xd src = randomCloud(rng, 12);
  const Eigen::Matrix3Xd dst = randomCloud(rng, 12);  // unrelated
  Sim3RansacParams params;
  params.max_iterations = 300;
  EXPECT_EQ(ransacSim3(src, dst, params).status, Sim3Status::kNoConsensus);
  params.min_inliers = 3;  // the old default: the sample itself is a "consensus"
  EXPECT_EQ(ransacSim3(src, dst, params).status, Sim3Status::kOk);
}

TEST(RansacTest, IsDeterministicForOneSeed) {
  const Problem p = makeProblem(37, 150, 0.4);
  Sim3RansacParams params;
  params.seed = 99;
  const Sim3Estimate a = ransacSim3(p.src, p.dst, params);
  Sim3Ransac reused(params);
  reused.estimate(p.dst, p.src);  // an unrelated call in between must not change the next result
  const Sim3Estimate b = reused.estimate(p.src, p.dst);
  ASSERT_EQ(a.status, Sim3Status::kOk);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.degenerate_samples, b.degenerate_samples);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.transform.rotation, b.transform.rotation);
  EXPECT_EQ(a.transform.translation, b.transform.translation);
  EXPECT_EQ(a.transform.scale, b.transform.scale);
}

TEST(RansacTest, RejectsHypothesesOutsideTheScaleBounds) {
  Problem p = makeProblem(41, 40, 0.0, 0.0);
  p.dst *= 10.0;  // true scale is now 10 x [0.5, 2], outside the default [0.2, 5]
  p.truth.scale *= 10.0;
  EXPECT_EQ(ransacSim3(p.src, p.dst, Sim3RansacParams{}).status, Sim3Status::kNoConsensus);
  Sim3RansacParams wide;
  wide.max_scale = 50.0;
  const Sim3Estimate e = ransacSim3(p.src, p.dst, wide);
  ASSERT_EQ(e.status, Sim3Status::kOk);
  EXPECT_NEAR(e.transform.scale, p.truth.scale, 1e-9);
}

TEST(RansacTest, ReportsNoConsensusWhenNothingAgrees) {
  std::mt19937_64 rng = flip_test::seededRng(43);
  const Eigen::Matrix3Xd src = randomCloud(rng, 30);
  const Eigen::Matrix3Xd dst = randomCloud(rng, 30);
  Sim3RansacParams params;
  params.min_inliers = 10;
  const Sim3Estimate e = ransacSim3(src, dst, params);
  EXPECT_EQ(e.status, Sim3Status::kNoConsensus);
  EXPECT_EQ(e.iterations, params.max_iterations);
}

TEST(RansacTest, StopsOnceAWantedConsensusWouldHaveBeenFound) {
  std::mt19937_64 rng = flip_test::seededRng(59);
  const Eigen::Matrix3Xd src = randomCloud(rng, 40);
  const Eigen::Matrix3Xd dst = randomCloud(rng, 40);
  Sim3RansacParams params;
  params.min_inliers = 3;  // every sample explains itself: 3 inliers are a "consensus"
  const Sim3Estimate any = ransacSim3(src, dst, params);
  EXPECT_EQ(any.status, Sim3Status::kOk);
  EXPECT_EQ(any.iterations, params.max_iterations);
  params.min_inlier_ratio = 0.3;
  const Sim3Estimate wanted = ransacSim3(src, dst, params);
  EXPECT_EQ(wanted.status, Sim3Status::kNoConsensus);
  const double k = std::log(1.0 - params.confidence) / std::log(1.0 - 0.3 * 0.3 * 0.3);
  EXPECT_EQ(wanted.iterations, static_cast<int>(std::ceil(k)));
  // A real 70 % consensus is still found, in about 11 iterations.
  const Problem p = makeProblem(61, 60, 0.3);
  const Sim3Estimate e = ransacSim3(p.src, p.dst, params);
  ASSERT_EQ(e.status, Sim3Status::kOk);
  EXPECT_EQ(std::set<int>(e.inliers.begin(), e.inliers.end()), p.true_inliers);
  EXPECT_LT(e.iterations, 60);
}

TEST(RansacTest, RejectsTooFewPointsBadSizesNonFiniteInputAndBadParameters) {
  const Problem p = makeProblem(47, 10, 0.0);
  const Eigen::Matrix3Xd two = p.src.leftCols(2);
  const Eigen::Matrix3Xd nine = p.dst.leftCols(9);
  EXPECT_EQ(ransacSim3(two, two, {}).status, Sim3Status::kTooFewPoints);
  EXPECT_EQ(ransacSim3(p.src, nine, {}).status, Sim3Status::kSizeMismatch);
  Eigen::Matrix3Xd bad = p.dst;
  bad(2, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ransacSim3(p.src, bad, {}).status, Sim3Status::kNonFinite);
  const auto statusWith = [&](auto edit) {
    Sim3RansacParams params;
    edit(params);
    return ransacSim3(p.src, p.dst, params).status;
  };
  EXPECT_EQ(statusWith([](auto& q) { q.inlier_threshold_m = 0.0; }),
            Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto& q) { q.confidence = 1.0; }), Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto& q) { q.max_iterations = 0; }), Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto& q) { q.min_inliers = 2; }), Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto& q) { q.max_scale = q.min_scale; }), Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto& q) { q.refine_iterations = -1; }), Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto& q) { q.min_inlier_ratio = 1.0; }), Sim3Status::kInvalidParameters);
  EXPECT_EQ(statusWith([](auto&) {}), Sim3Status::kOk);
}

}  // namespace
}  // namespace flip::planning
