// The Laplacian baselines' formation term: its gradient w.r.t. coefficients and durations against
// finite differences (complete graph, sparse mask, clique), and which agents its graphs hold.
#include "flip/planning/laplacian_formation.hpp"

#include "flip/planning/formations.hpp"
#include "flip_test/gradient_check.hpp"
#include "flip_test/seeded_random.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace flip::planning {
namespace {

constexpr int kPieces = 3;
constexpr int kSelf = 2;
constexpr double kStart = 2.0;

Trajectory line(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t0, double duration) {
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  c.row(1) = v.transpose();
  return Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

// A 7-agent formation flying along +x at 1 m/s; the own agent (slot 2) is the one optimized.
struct Scene {
  Eigen::Matrix3Xd desired;
  std::vector<Trajectory> others;
  std::vector<Neighbor> neighbors;
  PredictedNeighbors predicted;

  // jitter: how far (m) the others start from their places; climb: their vertical speeds differ
  // by this much per slot (m/s), so the shape changes over the stamps.
  explicit Scene(double jitter = 0.3, double climb = 0.1) {
    FormationSpec spec;
    spec.shape = FormationShape::kRandom;
    spec.agents = 7;
    spec.seed = 4;
    desired = makeFormation(spec).value();
    std::mt19937_64 rng = flip_test::seededRng(5);
    others.reserve(7);
    for (int k = 0; k < 7; ++k) {
      if (k == kSelf) continue;
      const Eigen::Vector3d p = desired.col(k) + jitter * flip_test::randomPoint(rng, 1.0);
      others.push_back(line(p, Eigen::Vector3d(1.0, 0.0, climb * k), 1.5, 3.0));
      neighbors.push_back({k, &others.back()});
    }
  }
  // Stamps kStart + 0.2 m: the later ones lie past the end of the optimized trajectory.
  void predict() {
    std::vector<double> stamps;
    for (int m = 0; m <= 20; ++m) stamps.push_back(kStart + 0.2 * m);
    const NeighborFilter filter{7, kSelf, false, kStart, nullptr};
    predictNeighbors(neighbors, stamps, filter, predicted);
  }
};

// Random coefficients near the own desired position, moving along +x at about 1 m/s.
Eigen::VectorXd randomPoint(const Eigen::Vector3d& start, unsigned long long seed) {
  auto rng = flip_test::seededRng(seed);
  Eigen::VectorXd x = flip_test::randomVector(rng, 18 * kPieces + kPieces, -1.0, 1.0);
  Coefficients c = Eigen::Map<Coefficients>(x.data(), 6 * kPieces, 3);
  c.array() *= 0.3;
  for (int i = 0; i < kPieces; ++i) {
    c.middleRows(6 * i + 3, 3) *= 0.2;
    c.row(6 * i) += (start + Eigen::Vector3d(0.9 * i, 0.0, 0.0)).transpose();
    c(6 * i + 1, 0) += 1.0;
  }
  Eigen::Map<Coefficients>(x.data(), 6 * kPieces, 3) = c;
  for (int i = 0; i < kPieces; ++i)
    x[18 * kPieces + i] = 0.8 + 0.15 * i + 0.03 * x[18 * kPieces + i];
  return x;
}

// The term as f(x), x = [vec(C) column-major, T].
flip_test::GradientCheck checkTerm(LaplacianFormation& term, double weight,
                                   const Eigen::VectorXd& x0) {
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const Coefficients c = Eigen::Map<const Coefficients>(x.data(), 6 * kPieces, 3);
    const Eigen::VectorXd T = x.tail(kPieces);
    Coefficients gc = Coefficients::Zero(6 * kPieces, 3);
    Eigen::VectorXd gT = Eigen::VectorXd::Zero(kPieces);
    const double cost = term.penalty(TrajectoryView{c, T, kStart}, weight, GradientSink{gc, gT});
    g.head(18 * kPieces) = Eigen::Map<const Eigen::VectorXd>(gc.data(), 18 * kPieces);
    g.tail(kPieces) = gT;
    return cost;
  };
  return flip_test::checkGradient(f, x0, 1e-6, 1.0);
}

EdgeMask ring(int n) {
  EdgeMask mask = EdgeMask::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mask(i, j) = mask(j, i) = 1.0;
    const int k = (i + 3) % n;
    mask(i, k) = mask(k, i) = 1.0;
  }
  return mask;
}

TEST(LaplacianFormationTest, GradientMatchesFiniteDifferencesInCoefficientsAndDurations) {
  Scene scene;
  scene.predict();
  const EdgeMask mask = ring(7);
  const ConsistencyParams consistency;
  for (int variant = 0; variant < 3; ++variant) {
    LaplacianStampsSetup setup;
    setup.desired = &scene.desired;
    setup.self_slot = kSelf;
    setup.predicted = &scene.predicted;
    if (variant == 1) setup.mask = &mask;
    if (variant == 2) setup.consistency = &consistency;
    LaplacianFormation term;
    const LaplacianStampsSummary summary = term.prepare(setup);
    ASSERT_EQ(summary.stamps, 21) << variant;
    for (unsigned long long seed = 1; seed <= 4; ++seed) {
      const Eigen::VectorXd x = randomPoint(scene.desired.col(kSelf), seed);
      const flip_test::GradientCheck r = checkTerm(term, 1000.0, x);
      EXPECT_LT(r.max_rel_error, 1e-5) << "variant " << variant << ": " << r.describe();
      EXPECT_GT(r.analytic.tail(kPieces).norm(), 1e-6) << "durations take part";
    }
  }
}

TEST(LaplacianFormationTest, IsZeroWhereTheOwnAgentCompletesTheDesiredShape) {
  Scene scene(0.0);
  scene.others.clear();
  scene.neighbors.clear();
  scene.others.reserve(7);
  for (int k = 0; k < 7; ++k) {
    if (k == kSelf) continue;
    scene.others.push_back(line(scene.desired.col(k), Eigen::Vector3d::Zero(), 0.0, 10.0));
    scene.neighbors.push_back({k, &scene.others.back()});
  }
  scene.predict();
  LaplacianStampsSetup setup;
  setup.desired = &scene.desired;
  setup.self_slot = kSelf;
  setup.predicted = &scene.predicted;
  LaplacianFormation term;
  ASSERT_EQ(term.prepare(setup).stamps, 21);
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = scene.desired.col(kSelf).transpose();
  const Eigen::VectorXd T = Eigen::VectorXd::Constant(1, 5.0);
  Coefficients gc = Coefficients::Zero(6, 3);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(1);
  EXPECT_LT(term.penalty({c, T, kStart}, 1000.0, {gc, gT}), 1e-18);
  c(0, 1) += 0.5;
  EXPECT_GT(term.penalty({c, T, kStart}, 1000.0, {gc, gT}), 1e-3);
}

TEST(LaplacianFormationTest, NeedsTwoNeighboursAndLeavesOutTheAbsentOnes) {
  Scene scene;
  const std::vector<Neighbor> all = scene.neighbors;
  scene.neighbors.resize(1);
  scene.predict();
  LaplacianStampsSetup setup;
  setup.desired = &scene.desired;
  setup.self_slot = kSelf;
  setup.predicted = &scene.predicted;
  LaplacianFormation term;
  EXPECT_EQ(term.prepare(setup).stamps, 0);
  EXPECT_TRUE(term.empty());
  scene.neighbors.assign(all.begin(), all.begin() + 2);
  scene.neighbors.push_back({0, &scene.others[3]});  // a duplicate slot: screened out
  scene.predict();
  const LaplacianStampsSummary summary = term.prepare(setup);
  EXPECT_EQ(summary.stamps, 21);
  EXPECT_DOUBLE_EQ(summary.mean_agents, 3.0);
  setup.self_slot = 7;
  EXPECT_EQ(term.prepare(setup).stamps, 0);
}

TEST(LaplacianFormationTest, TheSparseGraphDropsAgentsWithoutAnEdgeAmongThosePresent) {
  Scene scene;
  // Slot 6 is linked to slot 5 only, and slot 5 is absent.
  EdgeMask mask = EdgeMask::Ones(7, 7);
  mask.diagonal().setZero();
  mask.row(6).setZero();
  mask.col(6).setZero();
  mask(5, 6) = mask(6, 5) = 1.0;
  std::vector<Neighbor> without_5;
  for (const Neighbor& nb : scene.neighbors) {
    if (nb.slot != 5) without_5.push_back(nb);
  }
  scene.neighbors = without_5;
  scene.predict();
  LaplacianStampsSetup setup;
  setup.desired = &scene.desired;
  setup.self_slot = kSelf;
  setup.predicted = &scene.predicted;
  setup.mask = &mask;
  LaplacianFormation term;
  const LaplacianStampsSummary summary = term.prepare(setup);
  EXPECT_EQ(summary.stamps, 21);
  EXPECT_DOUBLE_EQ(summary.mean_agents, 5.0);  // self, 0, 1, 3, 4
}

TEST(LaplacianFormationTest, TheCliqueTestLeavesADisplacedNeighbourOut) {
  Scene scene(0.02, 0.0);
  scene.others[1] = line(scene.desired.col(1) + Eigen::Vector3d(0.0, 4.0, 0.0),
                         Eigen::Vector3d(1.0, 0.0, 0.0), 1.5, 3.0);
  scene.predict();
  const ConsistencyParams consistency;
  LaplacianStampsSetup setup;
  setup.desired = &scene.desired;
  setup.self_slot = kSelf;
  setup.predicted = &scene.predicted;
  setup.consistency = &consistency;
  LaplacianFormation term;
  const LaplacianStampsSummary summary = term.prepare(setup);
  EXPECT_EQ(summary.stamps, 21);
  EXPECT_DOUBLE_EQ(summary.mean_rejected, 1.0);
  EXPECT_DOUBLE_EQ(summary.mean_agents, 6.0);
}

}  // namespace
}  // namespace flip::planning
