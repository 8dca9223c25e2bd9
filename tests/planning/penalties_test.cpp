#include "flip/planning/penalties.hpp"

#include "flip_test/gradient_check.hpp"
#include "flip_test/sphere_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flip::planning {
namespace {

constexpr int kPieces = 3;

using flip_test::SphereField;

// Random smooth-ish coefficients around a straight flight along x at ~1 m/s.
Eigen::VectorXd randomPoint(unsigned long long seed) {
  auto rng = flip_test::seededRng(seed);
  Eigen::VectorXd x = flip_test::randomVector(rng, 18 * kPieces + kPieces, -1.0, 1.0);
  Coefficients c = Eigen::Map<Coefficients>(x.data(), 6 * kPieces, 3);
  c.array() *= 0.3;
  for (int i = 0; i < kPieces; ++i) {
    c.middleRows(6 * i + 3, 3) *= 0.2;  // keep jerk moderate so FD noise stays small
    c(6 * i + 0, 0) += 1.0 * i;         // start of piece i near x = i
    c(6 * i + 1, 0) += 1.0;             // velocity along x
  }
  Eigen::Map<Coefficients>(x.data(), 6 * kPieces, 3) = c;
  for (int i = 0; i < kPieces; ++i)
    x[18 * kPieces + i] = 0.8 + 0.15 * i + 0.03 * x[18 * kPieces + i];
  return x;
}

using Term = std::function<double(const TrajectoryView&, GradientSink)>;

// Wraps a term as f(x) with x = [vec(C) column-major, T].
flip_test::GradientCheck checkTerm(const Term& term, const Eigen::VectorXd& x0) {
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const Coefficients c = Eigen::Map<const Coefficients>(x.data(), 6 * kPieces, 3);
    const Eigen::VectorXd T = x.tail(kPieces);
    Coefficients gc = Coefficients::Zero(6 * kPieces, 3);
    Eigen::VectorXd gT = Eigen::VectorXd::Zero(kPieces);
    const TrajectoryView view{c, T, 2.0};
    const double cost = term(view, GradientSink{gc, gT});
    g.head(18 * kPieces) = Eigen::Map<const Eigen::VectorXd>(gc.data(), 18 * kPieces);
    g.tail(kPieces) = gT;
    return cost;
  };
  return flip_test::checkGradient(f, x0, 1e-6, 1.0);
}

TEST(FormationPenaltyTest, GradientMatchesFiniteDifferences) {
  std::vector<FormationTarget> targets;
  for (int m = 0; m <= 20; ++m) {
    targets.push_back({2.0 + 0.2 * m, Eigen::Vector3d(0.2 * m, 0.3, -0.1 * m)});
  }
  for (const double huber : {0.0, 0.5}) {
    for (unsigned long long seed = 1; seed <= 5; ++seed) {
      const auto r =
          checkTerm([&](const TrajectoryView& v,
                        GradientSink g) { return formationPenalty(v, targets, 300.0, huber, g); },
                    randomPoint(seed));
      EXPECT_LT(r.max_rel_error, 1e-5) << "huber " << huber << ": " << r.describe();
    }
  }
}

TEST(FormationPenaltyTest, HuberLossIsLinearFarFromTheTarget) {
  Coefficients c = Coefficients::Zero(6, 3);
  const Eigen::VectorXd T = Eigen::VectorXd::Constant(1, 2.0);
  const std::vector<FormationTarget> near{{1.0, {0.5, 0, 0}}}, far{{1.0, {3.0, 0, 0}}};
  Coefficients gc = Coefficients::Zero(6, 3);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(1);
  EXPECT_NEAR(formationPenalty({c, T, 0.0}, near, 1.0, 1.0, {gc, gT}), 0.25, 1e-12);
  EXPECT_NEAR(formationPenalty({c, T, 0.0}, far, 1.0, 1.0, {gc, gT}), 2.0 * 3.0 - 1.0, 1e-12);
  EXPECT_NEAR(formationPenalty({c, T, 0.0}, far, 1.0, 0.0, {gc, gT}), 9.0, 1e-12);
}

TEST(FormationPenaltyTest, IsZeroOnTheTargets) {
  Coefficients c = Coefficients::Zero(6, 3);
  c(1, 0) = 1.0;  // x = t
  const Eigen::VectorXd T = Eigen::VectorXd::Constant(1, 2.0);
  std::vector<FormationTarget> targets{{1.5, {0.5, 0, 0}}, {2.5, {1.5, 0, 0}}};
  Coefficients gc = Coefficients::Zero(6, 3);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(1);
  EXPECT_NEAR(formationPenalty({c, T, 1.0}, targets, 300.0, 0.0, {gc, gT}), 0.0, 1e-20);
  // A stamp past the end is compared with the end point.
  targets.push_back({10.0, {2.0, 1.0, 0}});
  EXPECT_NEAR(formationPenalty({c, T, 1.0}, targets, 1.0, 0.0, {gc, gT}), 1.0, 1e-12);
}

TEST(ObstaclePenaltyTest, GradientMatchesFiniteDifferences) {
  const SphereField field(Eigen::Vector3d(1.5, 0.4, 0.0), 0.3);
  IntegralPenaltyParams params;
  params.feasibility_weight = 0.0;
  params.obstacle_clearance = 0.8;
  for (unsigned long long seed = 1; seed <= 5; ++seed) {
    double cost = 0.0;
    const auto r = checkTerm(
        [&](const TrajectoryView& v, GradientSink g) {
          cost = integralPenalties(v, params, &field, nullptr, g).obstacle;
          return cost;
        },
        randomPoint(seed));
    EXPECT_GT(cost, 0.0);
    EXPECT_LT(r.max_rel_error, 1e-5) << r.describe();
  }
}

TEST(SwarmPenaltyTest, GradientMatchesFiniteDifferencesIncludingTheNeighboursMotion) {
  // A neighbour crossing the path: moving along y through x = 1.5 while we fly along x.
  Coefficients nc = Coefficients::Zero(6, 3);
  nc(0, 0) = 1.5;
  nc(0, 1) = -1.5;
  nc(1, 1) = 1.0;
  nc(2, 2) = 0.05;
  const Trajectory other(2.0, Eigen::VectorXd::Constant(1, 4.0), nc);
  SwarmPredictor predictor;
  predictor.build({Neighbor{1, &other}}, 1.5, 8.0, PredictionRule{});
  IntegralPenaltyParams params;
  params.feasibility_weight = 0.0;
  params.swarm_clearance = 1.2;
  for (unsigned long long seed = 1; seed <= 5; ++seed) {
    double cost = 0.0;
    const auto r = checkTerm(
        [&](const TrajectoryView& v, GradientSink g) {
          cost = integralPenalties(v, params, nullptr, &predictor, g).swarm;
          return cost;
        },
        randomPoint(seed));
    EXPECT_GT(cost, 0.0);
    EXPECT_LT(r.max_rel_error, 1e-5) << r.describe();
  }
}

TEST(FeasibilityPenaltyTest, GradientMatchesFiniteDifferences) {
  IntegralPenaltyParams params;
  params.max_vel = 0.9;
  params.max_acc = 0.5;
  params.max_jerk = 1.0;
  for (unsigned long long seed = 1; seed <= 5; ++seed) {
    double cost = 0.0;
    const auto r = checkTerm(
        [&](const TrajectoryView& v, GradientSink g) {
          cost = integralPenalties(v, params, nullptr, nullptr, g).feasibility;
          return cost;
        },
        randomPoint(seed));
    EXPECT_GT(cost, 0.0);
    EXPECT_LT(r.max_rel_error, 1e-5) << r.describe();
  }
}

TEST(IntegralPenaltiesTest, AllTermsTogetherSumTheirParts) {
  const SphereField field(Eigen::Vector3d(1.5, 0.4, 0.0), 0.3);
  IntegralPenaltyParams params;
  params.max_vel = 0.9;
  params.obstacle_clearance = 0.8;
  const Eigen::VectorXd x = randomPoint(7);
  const Coefficients c = Eigen::Map<const Coefficients>(x.data(), 6 * kPieces, 3);
  const Eigen::VectorXd T = x.tail(kPieces);
  Coefficients gc = Coefficients::Zero(6 * kPieces, 3);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(kPieces);
  const auto both = integralPenalties({c, T, 2.0}, params, &field, nullptr, {gc, gT});
  EXPECT_GT(both.obstacle, 0.0);
  EXPECT_GT(both.feasibility, 0.0);
  EXPECT_DOUBLE_EQ(both.total(), both.obstacle + both.feasibility);
}

TEST(IntegralPenaltiesTest, InactiveWhenFarFromEverything) {
  const SphereField field(Eigen::Vector3d(50.0, 50.0, 0.0), 0.3);
  IntegralPenaltyParams params;
  params.max_vel = 10.0;
  params.max_acc = 100.0;
  params.max_jerk = 1000.0;
  const Eigen::VectorXd x = randomPoint(3);
  const Coefficients c = Eigen::Map<const Coefficients>(x.data(), 6 * kPieces, 3);
  const Eigen::VectorXd T = x.tail(kPieces);
  Coefficients gc = Coefficients::Zero(6 * kPieces, 3);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(kPieces);
  EXPECT_EQ(integralPenalties({c, T, 2.0}, params, &field, nullptr, {gc, gT}).total(), 0.0);
  EXPECT_EQ(gc.norm(), 0.0);
  EXPECT_EQ(gT.norm(), 0.0);
}

}  // namespace
}  // namespace flip::planning
