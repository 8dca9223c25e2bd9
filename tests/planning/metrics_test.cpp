// Tests for the formation metrics: e_dist (Sim(3)-aligned, FLIP Eq. 1) and the normalized-Laplacian
// distance with finite-difference gradient checks.
#include "flip/planning/metrics.hpp"

#include "flip/planning/formations.hpp"
#include "flip_test/gradient_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace flip::planning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Matrix3Xd shape(FormationShape s, int agents = 20) {
  FormationSpec spec;
  spec.shape = s;
  spec.agents = agents;
  spec.seed = 11;
  return makeFormation(spec).value();
}

Sim3 randomSim3(std::mt19937_64& rng) {
  const Eigen::VectorXd q = flip_test::randomVector(rng, 4, -1.0, 1.0);
  Sim3 t;
  t.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  t.scale = flip_test::randomVector(rng, 1, 0.05, 20.0)[0];
  t.translation = flip_test::randomVector(rng, 3, -100.0, 100.0);
  return t;
}

// Mean distance of the desired points to their centroid: the "formation size" of the tests.
double meanRadius(const Eigen::Matrix3Xd& p) {
  return (p.colwise() - p.rowwise().mean()).colwise().norm().mean();
}

Eigen::Matrix3Xd flatten3(const Eigen::VectorXd& x) {
  return Eigen::Map<const Eigen::Matrix3Xd>(x.data(), 3, x.size() / 3);
}

const std::vector<FormationShape> kShapes = {FormationShape::kCube, FormationShape::kHeart,
                                             FormationShape::kCone, FormationShape::kRandom,
                                             FormationShape::kRectangle};

TEST(FormationErrorTest, IsZeroForAnySim3OfTheDesiredFormation) {
  std::mt19937_64 rng = flip_test::seededRng(1);
  for (const FormationShape s : kShapes) {
    const Eigen::Matrix3Xd desired = shape(s);
    for (int trial = 0; trial < 10; ++trial) {
      const Sim3 move = randomSim3(rng);
      const FormationError e = formationError(move.apply(desired), desired);
      ASSERT_EQ(e.status, FormationErrorStatus::kOk) << toString(s);
      EXPECT_LT(e.value, 1e-9) << toString(s) << " scale " << move.scale;
      EXPECT_NEAR(e.alignment.scale * move.scale, 1.0, 1e-9);
      EXPECT_EQ(e.agents, 20);
    }
  }
}

TEST(FormationErrorTest, DoesNotChangeWhenTheActualSwarmIsMoved) {
  std::mt19937_64 rng = flip_test::seededRng(2);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCube);
  const Eigen::Matrix3Xd actual = desired + flatten3(flip_test::randomVector(rng, 60, -0.4, 0.4));
  const double reference = formationError(actual, desired).value;
  EXPECT_GT(reference, 0.05);
  for (int trial = 0; trial < 10; ++trial) {
    const FormationError e = formationError(randomSim3(rng).apply(actual), desired);
    ASSERT_TRUE(hasValue(e.status));
    EXPECT_NEAR(e.value, reference, 1e-9 * reference);
  }
}

TEST(FormationErrorTest, NeverExceedsTheRmsOfAPerturbation) {
  std::mt19937_64 rng = flip_test::seededRng(3);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kRandom);
  for (const double size : {0.01, 0.1, 0.5}) {
    const Eigen::Matrix3Xd noise = flatten3(flip_test::randomVector(rng, 60, -size, size));
    const double rms = std::sqrt(noise.colwise().squaredNorm().mean());
    const FormationError e = formationError(desired + noise, desired);
    EXPECT_LE(e.value, rms) << size;
    EXPECT_GT(e.value, 0.3 * rms) << size;  // a perturbation cannot be aligned away
    EXPECT_GE(e.max_residual, e.value);
  }
}

TEST(FormationErrorTest, ACollapsedSwarmScoresTheFormationRadius) {
  for (const FormationShape s : kShapes) {
    const Eigen::Matrix3Xd desired = shape(s);
    const Eigen::Matrix3Xd actual = Eigen::Vector3d(4.0, -2.0, 7.0).replicate(1, 20);
    const FormationError e = formationError(actual, desired);
    EXPECT_EQ(e.status, FormationErrorStatus::kDegenerate) << toString(s);
    EXPECT_NEAR(e.value, meanRadius(desired), 1e-9) << toString(s);
  }
}

TEST(FormationErrorTest, IsLargeForATinyOrScrambledSwarm) {
  std::mt19937_64 rng = flip_test::seededRng(4);
  for (const FormationShape s : kShapes) {
    const Eigen::Matrix3Xd desired = shape(s);
    const double radius = meanRadius(desired);
    const Eigen::Matrix3Xd tiny =
        (1e-3 * flatten3(flip_test::randomVector(rng, 60, -1.0, 1.0))).colwise() +
        Eigen::Vector3d(1.0, 2.0, 3.0);
    EXPECT_GT(formationError(tiny, desired).value, 0.5 * radius) << toString(s);
    std::vector<int> order(20);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    Eigen::Matrix3Xd scrambled(3, 20);
    for (int i = 0; i < 20; ++i) scrambled.col(i) = desired.col(order[static_cast<std::size_t>(i)]);
    EXPECT_GT(formationError(scrambled, desired).value, 0.5 * radius) << toString(s);
  }
}

TEST(FormationErrorTest, SubsetIgnoresAbnormalAgents) {
  std::mt19937_64 rng = flip_test::seededRng(5);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCube);
  Eigen::Matrix3Xd actual = randomSim3(rng).apply(desired);
  actual.col(3) += Eigen::Vector3d(50.0, 0.0, 0.0);
  actual.col(7) = Eigen::Vector3d(kNaN, kNaN, kNaN);
  std::vector<bool> normal(20, true);
  normal[3] = normal[7] = false;
  std::vector<int> normal_ids;
  for (int i = 0; i < 20; ++i) {
    if (normal[static_cast<std::size_t>(i)]) normal_ids.push_back(i);
  }
  EXPECT_EQ(formationError(actual, desired).status, FormationErrorStatus::kNonFinite);
  actual.col(7) = actual.col(6);
  EXPECT_GT(formationError(actual, desired).value, 0.1);
  actual.col(7) = Eigen::Vector3d(kNaN, kNaN, kNaN);
  const FormationError subset = formationErrorSubset(actual, desired, normal_ids);
  const FormationError masked = formationErrorMasked(actual, desired, normal);
  ASSERT_EQ(subset.status, FormationErrorStatus::kOk);
  ASSERT_EQ(masked.status, FormationErrorStatus::kOk);
  EXPECT_LT(subset.value, 1e-9);
  EXPECT_EQ(subset.agents, 18);
  EXPECT_DOUBLE_EQ(masked.value, subset.value);
}

TEST(FormationErrorTest, ReportsBadSelectionsAndSizes) {
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCube);
  const Eigen::Matrix3Xd& actual = desired;  // the swarm exactly in formation
  EXPECT_EQ(formationErrorSubset(actual, desired, {0, 1, 20}).status,
            FormationErrorStatus::kBadSelection);
  EXPECT_EQ(formationErrorSubset(actual, desired, {0, -1, 2}).status,
            FormationErrorStatus::kBadSelection);
  EXPECT_EQ(formationErrorSubset(actual, desired, {0, 1, 1, 2}).status,
            FormationErrorStatus::kBadSelection);
  EXPECT_EQ(formationErrorMasked(actual, desired, std::vector<bool>(19, true)).status,
            FormationErrorStatus::kSizeMismatch);
  EXPECT_EQ(formationError(actual.leftCols(19), desired).status,
            FormationErrorStatus::kSizeMismatch);
  const FormationError two = formationErrorSubset(actual, desired, {4, 9});
  EXPECT_EQ(two.status, FormationErrorStatus::kTooFewAgents);
  EXPECT_TRUE(std::isnan(two.value));
  EXPECT_FALSE(hasValue(two.status));
  EXPECT_EQ(formationErrorMasked(actual, desired, std::vector<bool>(20, false)).status,
            FormationErrorStatus::kTooFewAgents);
}

TEST(FormationErrorTest, TimeAverageSkipsInstantsWithoutAValue) {
  FormationErrorAverage average;
  EXPECT_TRUE(std::isnan(average.mean()));
  FormationError e;
  e.status = FormationErrorStatus::kOk;
  e.value = 1.0;
  average.add(e);
  e.status = FormationErrorStatus::kDegenerate;
  e.value = 3.0;
  average.add(e);
  average.add(FormationError{});  // kTooFewAgents, NaN
  EXPECT_DOUBLE_EQ(average.mean(), 2.0);
  EXPECT_EQ(average.samples(), 2);
  EXPECT_EQ(average.skipped(), 1);
}

TEST(LaplacianDistanceTest, IsZeroAtTheDesiredShapeAndItsSim3Images) {
  std::mt19937_64 rng = flip_test::seededRng(6);
  for (const FormationShape s : kShapes) {
    const Eigen::Matrix3Xd desired = shape(s);
    LaplacianDistance distance;
    ASSERT_EQ(distance.setDesired(desired), LaplacianStatus::kOk);
    Eigen::Matrix3Xd grad;
    const LaplacianResult at_desired = distance.evaluate(desired, &grad);
    ASSERT_EQ(at_desired.status, LaplacianStatus::kOk);
    EXPECT_LT(at_desired.value, 1e-24);
    EXPECT_LT(grad.cwiseAbs().maxCoeff(), 1e-12);
    for (int trial = 0; trial < 5; ++trial) {
      EXPECT_LT(distance.evaluate(randomSim3(rng).apply(desired)).value, 1e-20) << toString(s);
    }
  }
}

TEST(LaplacianDistanceTest, IsInvariantToSim3OfTheActualPositions) {
  std::mt19937_64 rng = flip_test::seededRng(7);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCone);
  const Eigen::Matrix3Xd actual = desired + flatten3(flip_test::randomVector(rng, 60, -0.5, 0.5));
  const double reference = laplacianDistance(actual, desired).value;
  EXPECT_GT(reference, 1e-4);
  for (int trial = 0; trial < 5; ++trial) {
    EXPECT_NEAR(laplacianDistance(randomSim3(rng).apply(actual), desired).value, reference,
                1e-9 * reference);
  }
}

TEST(LaplacianDistanceTest, GradientMatchesFiniteDifferencesForAllAgents) {
  std::mt19937_64 rng = flip_test::seededRng(8);
  for (const int n : {3, 7, 20}) {
    const Eigen::Matrix3Xd desired = flatten3(flip_test::randomVector(rng, 3 * n, -3.0, 3.0));
    LaplacianDistance distance;
    ASSERT_EQ(distance.setDesired(desired), LaplacianStatus::kOk);
    const auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      Eigen::Matrix3Xd grad;
      const LaplacianResult r = distance.evaluate(flatten3(x), &grad);
      g = Eigen::Map<const Eigen::VectorXd>(grad.data(), grad.size());
      return r.value;
    };
    const Eigen::VectorXd x = flip_test::randomVector(rng, 3 * n, -3.0, 3.0);
    const flip_test::GradientCheck check = flip_test::checkGradient(f, x, 1e-6, 1e-3);
    EXPECT_LT(check.max_rel_error, 1e-5) << "n=" << n << " " << check.describe();
    EXPECT_GT(check.analytic.norm(), 1e-3);
  }
}

TEST(LaplacianDistanceTest, SingleAgentGradientMatchesFiniteDifferencesAndTheFullGradient) {
  std::mt19937_64 rng = flip_test::seededRng(9);
  const int n = 12;
  const Eigen::Matrix3Xd desired = shape(FormationShape::kRandom, n);
  LaplacianDistance distance;
  ASSERT_EQ(distance.setDesired(desired), LaplacianStatus::kOk);
  const Eigen::Matrix3Xd positions =
      desired + flatten3(flip_test::randomVector(rng, 3 * n, -1.0, 1.0));
  Eigen::Matrix3Xd full;
  ASSERT_EQ(distance.evaluate(positions, &full).status, LaplacianStatus::kOk);
  for (const int k : {0, 5, n - 1}) {
    const auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      Eigen::Matrix3Xd p = positions;
      p.col(k) = x;
      Eigen::Vector3d grad;
      const LaplacianResult r = distance.evaluateAgent(p, k, &grad);
      g = grad;
      return r.value;
    };
    const flip_test::GradientCheck check =
        flip_test::checkGradient(f, positions.col(k), 1e-6, 1e-3);
    EXPECT_LT(check.max_rel_error, 1e-5) << "agent " << k << " " << check.describe();
    EXPECT_LT((check.analytic - full.col(k)).norm(), 1e-12 * (1.0 + full.col(k).norm()));
  }
}

TEST(LaplacianDistanceTest, GradientHasNoTranslationRotationOrScaleComponent) {
  std::mt19937_64 rng = flip_test::seededRng(10);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kHeart);
  const Eigen::Matrix3Xd p = desired + flatten3(flip_test::randomVector(rng, 60, -0.5, 0.5));
  Eigen::Matrix3Xd g;
  ASSERT_EQ(laplacianDistance(p, desired, &g).status, LaplacianStatus::kOk);
  const double size = g.norm() * p.norm();
  EXPECT_GT(g.norm(), 1e-6);
  EXPECT_LT(g.rowwise().sum().norm(), 1e-10 * g.norm());  // translation
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double radial = 0.0;
  for (int i = 0; i < p.cols(); ++i) {
    torque += p.col(i).cross(g.col(i));
    radial += p.col(i).dot(g.col(i));
  }
  EXPECT_LT(torque.norm(), 1e-10 * size);     // rotation
  EXPECT_LT(std::abs(radial), 1e-10 * size);  // uniform scale
}

TEST(LaplacianDistanceTest, ReportsBadInput) {
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCube, 8);
  LaplacianDistance distance;
  EXPECT_EQ(distance.evaluate(desired).status, LaplacianStatus::kNoDesired);
  EXPECT_EQ(distance.setDesired(desired.leftCols(1)), LaplacianStatus::kTooFewAgents);
  EXPECT_EQ(distance.setDesired(Eigen::Vector3d::Ones().replicate(1, 5)),
            LaplacianStatus::kDegenerate);
  ASSERT_EQ(distance.setDesired(desired), LaplacianStatus::kOk);
  EXPECT_EQ(distance.evaluate(desired.leftCols(7)).status, LaplacianStatus::kSizeMismatch);
  Eigen::Matrix3Xd bad = desired;
  bad(2, 4) = kNaN;
  EXPECT_EQ(distance.evaluate(bad).status, LaplacianStatus::kNonFinite);
  EXPECT_EQ(distance.evaluate(Eigen::Vector3d::Zero().replicate(1, 8)).status,
            LaplacianStatus::kDegenerate);
  Eigen::Vector3d g;
  EXPECT_EQ(distance.evaluateAgent(desired, 8, &g).status, LaplacianStatus::kBadAgent);
  EXPECT_EQ(distance.evaluateAgent(desired, -1, &g).status, LaplacianStatus::kBadAgent);
  EXPECT_TRUE(std::isnan(distance.evaluate(bad).value));
}

// A random connected mask: a ring through all agents plus about a third of the other edges.
EdgeMask randomMask(std::mt19937_64& rng, int n) {
  EdgeMask mask = EdgeMask::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (i != j) mask(i, j) = mask(j, i) = 1.0;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (flip_test::uniform(rng, 0.0, 1.0) < 0.3) mask(i, j) = mask(j, i) = 1.0;
    }
  }
  return mask;
}

TEST(MaskedLaplacianDistanceTest, IsZeroAtTheDesiredShapeAndItsSim3Images) {
  std::mt19937_64 rng = flip_test::seededRng(12);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCube);
  const EdgeMask mask = randomMask(rng, 20);
  LaplacianDistance distance;
  ASSERT_EQ(distance.setDesired(desired, mask), LaplacianStatus::kOk);
  EXPECT_TRUE(distance.masked());
  EXPECT_LT(distance.evaluate(desired).value, 1e-24);
  for (int trial = 0; trial < 3; ++trial) {
    EXPECT_LT(distance.evaluate(randomSim3(rng).apply(desired)).value, 1e-20);
  }
}

TEST(MaskedLaplacianDistanceTest, GradientMatchesFiniteDifferencesForAllAgentsAndOne) {
  std::mt19937_64 rng = flip_test::seededRng(13);
  for (const int n : {3, 8, 20}) {
    const Eigen::Matrix3Xd desired = flatten3(flip_test::randomVector(rng, 3 * n, -3.0, 3.0));
    const EdgeMask mask = randomMask(rng, n);
    LaplacianDistance distance;
    ASSERT_EQ(distance.setDesired(desired, mask), LaplacianStatus::kOk);
    const auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      Eigen::Matrix3Xd grad;
      const LaplacianResult r = distance.evaluate(flatten3(x), &grad);
      g = Eigen::Map<const Eigen::VectorXd>(grad.data(), grad.size());
      return r.value;
    };
    const Eigen::VectorXd x = flip_test::randomVector(rng, 3 * n, -3.0, 3.0);
    const flip_test::GradientCheck check = flip_test::checkGradient(f, x, 1e-6, 1e-3);
    EXPECT_LT(check.max_rel_error, 1e-5) << "n=" << n << " " << check.describe();
    EXPECT_GT(check.analytic.norm(), 1e-3);
    const Eigen::Matrix3Xd positions = flatten3(x);
    for (const int k : {0, n - 1}) {
      Eigen::Vector3d one;
      ASSERT_EQ(distance.evaluateAgent(positions, k, &one).status, LaplacianStatus::kOk);
      EXPECT_LT((one - flatten3(check.analytic).col(k)).norm(), 1e-9 * (1.0 + one.norm()));
    }
  }
}

TEST(MaskedLaplacianDistanceTest, AFullMaskIsTheCompleteGraph) {
  std::mt19937_64 rng = flip_test::seededRng(14);
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCone);
  const Eigen::Matrix3Xd p = desired + flatten3(flip_test::randomVector(rng, 60, -0.5, 0.5));
  EdgeMask full = EdgeMask::Ones(20, 20);
  full.diagonal().setZero();
  Eigen::Matrix3Xd g_masked, g_complete;
  const double masked = laplacianDistance(p, desired, full, &g_masked).value;
  const double complete = laplacianDistance(p, desired, &g_complete).value;
  EXPECT_NEAR(masked, complete, 1e-12 * complete);
  EXPECT_LT((g_masked - g_complete).norm(), 1e-10 * g_complete.norm());
}

TEST(MaskedLaplacianDistanceTest, MovingAnAgentAlongNoEdgeOfItsOwnStillCountsThroughItsEdges) {
  // A path 0-1-2-3: agent 0's only edge is to 1, so its distance to 3 does not enter f.
  Eigen::Matrix3Xd desired(3, 4);
  desired << 0, 1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0;
  EdgeMask path = EdgeMask::Zero(4, 4);
  for (int i = 0; i < 3; ++i) path(i, i + 1) = path(i + 1, i) = 1.0;
  Eigen::Matrix3Xd moved = desired;
  moved.col(0) = Eigen::Vector3d(1.0, 1.0, 0.0);  // same distance to agent 1, other distance to 3
  const LaplacianResult r = laplacianDistance(moved, desired, path);
  ASSERT_EQ(r.status, LaplacianStatus::kOk);
  EXPECT_LT(r.value, 1e-24);
  EXPECT_GT(laplacianDistance(moved, desired).value, 1e-3);
}

TEST(MaskedLaplacianDistanceTest, ReportsBadMasks) {
  const Eigen::Matrix3Xd desired = shape(FormationShape::kCube, 6);
  LaplacianDistance distance;
  EXPECT_EQ(distance.setDesired(desired, EdgeMask::Zero(5, 5)), LaplacianStatus::kBadMask);
  EdgeMask asymmetric = EdgeMask::Ones(6, 6);
  asymmetric.diagonal().setZero();
  asymmetric(0, 1) = 0.0;
  EXPECT_EQ(distance.setDesired(desired, asymmetric), LaplacianStatus::kBadMask);
  EdgeMask diagonal = EdgeMask::Ones(6, 6);
  EXPECT_EQ(distance.setDesired(desired, diagonal), LaplacianStatus::kBadMask);
  EdgeMask fractional = EdgeMask::Ones(6, 6) * 0.5;
  fractional.diagonal().setZero();
  EXPECT_EQ(distance.setDesired(desired, fractional), LaplacianStatus::kBadMask);
  EdgeMask isolated = EdgeMask::Ones(6, 6);
  isolated.diagonal().setZero();
  isolated.row(3).setZero();
  isolated.col(3).setZero();
  EXPECT_EQ(distance.setDesired(desired, isolated), LaplacianStatus::kDegenerate);
  EXPECT_EQ(distance.evaluate(desired).status, LaplacianStatus::kNoDesired);
}

// The paper's section V observation: on the elongated 13.5 m x 1.5 m rectangle the Laplacian
// distance barely sees a short-axis error, while e_dist weighs both axes alike.
TEST(LaplacianDistanceTest, IsBlindToShortAxisErrorsOfTheElongatedRectangle) {
  const double step = 0.1;
  const auto sensitivities = [step](const Eigen::Matrix3Xd& desired) {
    LaplacianDistance distance;
    EXPECT_EQ(distance.setDesired(desired), LaplacianStatus::kOk);
    Eigen::Vector2d laplacian = Eigen::Vector2d::Zero(), edist = Eigen::Vector2d::Zero();
    for (int k = 0; k < desired.cols(); ++k) {
      for (int axis = 0; axis < 2; ++axis) {
        Eigen::Matrix3Xd moved = desired;
        moved(axis, k) += step;
        laplacian[axis] += distance.evaluate(moved).value;
        edist[axis] += formationError(moved, desired).value;
      }
    }
    return std::make_pair(laplacian, edist);
  };
  const auto [lap_rect, edist_rect] = sensitivities(shape(FormationShape::kRectangle));
  EXPECT_LT(lap_rect.y(), 0.2 * lap_rect.x());  // short axis (y) vs long axis (x)
  EXPECT_NEAR(edist_rect.y() / edist_rect.x(), 1.0, 0.05);
  // Not an artefact of the axis choice: on a square both axes count alike.
  const auto [lap_square, edist_square] = sensitivities(shape(FormationShape::kRectangle, 4));
  EXPECT_NEAR(lap_square.y() / lap_square.x(), 1.0, 0.05);
  EXPECT_NEAR(edist_square.y() / edist_square.x(), 1.0, 0.05);
}

}  // namespace
}  // namespace flip::planning
