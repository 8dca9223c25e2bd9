// PlanCost: the assembled cost of a planning cycle (time map, MINCO, energy, time, formation -
// OFPS targets or a Laplacian baseline's term - obstacle, swarm with a stale neighbour's margin,
// feasibility), against finite differences.
#include "flip/planning/plan_cost.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flip_test/gradient_check.hpp"
#include "flip_test/seeded_random.hpp"
#include "flip_test/sphere_field.hpp"

namespace flip::planning {
namespace {

using flip_test::SphereField;

Trajectory line(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t0, double duration) {
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  c.row(1) = v.transpose();
  return Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

constexpr int kPieces = 4;

// A 6 m flight along +x at about 1 m/s past an obstacle, a crossing neighbour and a stale one.
struct Scene {
  SphereField field{Eigen::Vector3d(3.0, 0.6, 1.5), 0.5};
  Trajectory crossing = line(Eigen::Vector3d(2.0, -2.0, 1.5), Eigen::Vector3d(0, 1.0, 0), 10.0, 6);
  // Last heard 5 s before the start: stale, held at its end (4.5, -0.4), owed the full 0.6 m.
  Trajectory stale = line(Eigen::Vector3d(4.5, -0.4, 1.5), Eigen::Vector3d::Zero(), 5.0, 1.0);
  SwarmPredictor swarm;
  PlanCostSetup setup;

  Scene() {
    swarm.build({Neighbor{1, &crossing}, Neighbor{2, &stale}}, 10.0, 20.0, PredictionRule{});
    setup.t0 = 10.0;
    setup.head.col(0) = Eigen::Vector3d(0.0, 0.0, 1.5);
    setup.head.col(1) = Eigen::Vector3d(0.8, 0.0, 0.0);
    setup.tail.col(0) = Eigen::Vector3d(6.0, 0.0, 1.5);
    setup.pieces = kPieces;
    for (int k = 0; k <= 10; ++k) {
      setup.targets.push_back({10.0 + 0.4 * k, Eigen::Vector3d(0.5 * k, 0.2, 1.5)});
    }
    setup.w_formation = 300.0;
    setup.formation_huber_m = 0.3;  // some targets beyond it: the linear branch is checked too
    setup.integral.swarm_clearance = 1.0;
    setup.integral.obstacle_clearance = 0.8;
    setup.integral.max_vel = 0.9;  // the feasibility term is active
    setup.integral.max_acc = 1.0;
    setup.field = &field;
    setup.swarm = &swarm;
  }
};

Eigen::VectorXd randomVariables(std::mt19937_64& rng) {
  Eigen::Matrix3Xd q(3, kPieces - 1);
  for (int i = 0; i < kPieces - 1; ++i) {
    q.col(i) = Eigen::Vector3d(1.5 * (i + 1), 0.0, 1.5) + 0.3 * flip_test::randomPoint(rng, 1.0);
  }
  Eigen::VectorXd T(kPieces);
  for (int i = 0; i < kPieces; ++i) T[i] = flip_test::uniform(rng, 1.2, 2.0);
  return PlanCost::variables(q, T);
}

TEST(PlanCostTest, TheAssembledGradientMatchesFiniteDifferences) {
  Scene scene;
  ASSERT_EQ(scene.swarm.staleCount(), 1);
  PlanCost cost;
  cost.reset(scene.setup);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) { return cost.evaluate(x, g); };
  std::mt19937_64 rng = flip_test::seededRng(11);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd x = randomVariables(rng);
    Eigen::VectorXd g;
    cost.evaluate(x, g);
    // Every term takes part at these points.
    EXPECT_GT(cost.lastFormation(), 0.0) << trial;
    EXPECT_GT(cost.lastPenalties().feasibility, 0.0) << trial;
    const flip_test::GradientCheck r = flip_test::checkGradient(f, x, 1e-6, 1.0);
    EXPECT_LT(r.max_rel_error, 1e-5) << "trial " << trial << ": " << r.describe();
  }
}

TEST(PlanCostTest, TheObstacleAndBothNeighboursPushTheStraightFlight) {
  Scene scene;
  PlanCost cost;
  cost.reset(scene.setup);
  Eigen::Matrix3Xd q(3, kPieces - 1);
  for (int i = 0; i < kPieces - 1; ++i) q.col(i) = Eigen::Vector3d(1.5 * (i + 1), 0.0, 1.5);
  const Eigen::VectorXd x = PlanCost::variables(q, Eigen::VectorXd::Constant(kPieces, 1.5));
  Eigen::VectorXd g;
  const double total = cost.evaluate(x, g);
  EXPECT_GT(cost.lastPenalties().obstacle, 0.0);
  EXPECT_GT(cost.lastPenalties().swarm, 0.0);
  EXPECT_TRUE(std::isfinite(total));
  EXPECT_TRUE(g.allFinite());
  // The trajectory of the evaluated point starts where the setup says and keeps its pieces.
  const Trajectory t = cost.trajectory();
  EXPECT_DOUBLE_EQ(t.startTime(), 10.0);
  EXPECT_EQ(t.pieceCount(), kPieces);
  EXPECT_LT((t.positionAt(10.0) - scene.setup.head.col(0)).norm(), 1e-9);
  EXPECT_LT((t.positionAt(t.endTime()) - scene.setup.tail.col(0)).norm(), 1e-9);
}

TEST(PlanCostTest, ASwarmTermWithoutTheStaleMarginCostsLess) {
  // The same scene with the stale neighbour fresh (no margin): less swarm cost near it.
  Scene with_margin;
  Scene fresh;
  fresh.stale = line(Eigen::Vector3d(4.5, -0.4, 1.5), Eigen::Vector3d::Zero(), 9.5, 20.0);
  fresh.swarm.build({Neighbor{1, &fresh.crossing}, Neighbor{2, &fresh.stale}}, 10.0, 20.0,
                    PredictionRule{});
  ASSERT_EQ(fresh.swarm.staleCount(), 0);
  Eigen::Matrix3Xd q(3, kPieces - 1);
  for (int i = 0; i < kPieces - 1; ++i) q.col(i) = Eigen::Vector3d(1.5 * (i + 1), 0.0, 1.5);
  const Eigen::VectorXd x = PlanCost::variables(q, Eigen::VectorXd::Constant(kPieces, 1.5));
  PlanCost a;
  PlanCost b;
  a.reset(with_margin.setup);
  b.reset(fresh.setup);
  Eigen::VectorXd g;
  a.evaluate(x, g);
  b.evaluate(x, g);
  EXPECT_GT(a.lastPenalties().swarm, b.lastPenalties().swarm);
}

TEST(PlanCostTest, TheAssembledGradientWithALaplacianTermMatchesFiniteDifferences) {
  // The same scene with the Laplacian term instead of the targets: a 5-agent formation whose
  // other four fly along +x beside the own agent (slot 0), in and out of shape.
  Scene scene;
  scene.setup.targets.clear();
  Eigen::Matrix3Xd desired(3, 5);
  desired << 0, 1.5, 1.5, -1.5, -1.5, 0, 1.5, -1.5, 1.5, -1.5, 0, 0.3, -0.2, 0.0, 0.4;
  std::vector<Trajectory> others;
  std::vector<Neighbor> neighbors;
  others.reserve(4);
  for (int k = 1; k < 5; ++k) {
    const Eigen::Vector3d p = desired.col(k) + Eigen::Vector3d(0.2 * k, 0.0, 1.5);
    others.push_back(line(p, Eigen::Vector3d(1.0, 0.05 * k, 0.0), 9.5, 5.0));
    neighbors.push_back({k, &others.back()});
  }
  std::vector<double> stamps;
  for (int m = 0; m <= 20; ++m) stamps.push_back(10.0 + 0.2 * m);
  PredictedNeighbors predicted;
  predictNeighbors(neighbors, stamps, NeighborFilter{5, 0, false, 10.0, nullptr}, predicted);
  LaplacianStampsSetup term_setup;
  term_setup.desired = &desired;
  term_setup.self_slot = 0;
  term_setup.predicted = &predicted;
  LaplacianFormation term;
  ASSERT_EQ(term.prepare(term_setup).stamps, 21);
  scene.setup.laplacian = &term;
  scene.setup.w_laplacian = 2000.0;
  PlanCost cost;
  cost.reset(scene.setup);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) { return cost.evaluate(x, g); };
  std::mt19937_64 rng = flip_test::seededRng(12);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd x = randomVariables(rng);
    Eigen::VectorXd g;
    cost.evaluate(x, g);
    EXPECT_GT(cost.lastFormation(), 0.0) << trial;
    const flip_test::GradientCheck r = flip_test::checkGradient(f, x, 1e-6, 1.0);
    EXPECT_LT(r.max_rel_error, 1e-5) << "trial " << trial << ": " << r.describe();
  }
}

}  // namespace
}  // namespace flip::planning
