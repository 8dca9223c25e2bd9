// SwarmPredictor: which neighbours the swarm term visits, the culling by the initial guess, and
// the stale neighbours it keeps with their margin.
#include "flip/planning/swarm_predictor.hpp"

#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "flip_test/seeded_random.hpp"

namespace flip::planning {
namespace {

// A single piece from p at constant velocity v, starting at t0, lasting `duration` s.
Trajectory moving(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t0,
                  double duration = 10.0) {
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  c.row(1) = v.transpose();
  return Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

std::map<int, double> visited(const SwarmPredictor& s, double t, const Eigen::Vector3d& p,
                              double radius, bool include_far = false) {
  std::map<int, double> out;  // slot -> margin
  s.forEachNear(
      t, p, radius,
      [&](int slot, const Eigen::Vector3d&, const Eigen::Vector3d&, double margin) {
        out[slot] = margin;
      },
      include_far);
  return out;
}

TEST(SwarmPredictorTest, VisitsExactlyTheNeighboursThatCanBeWithinTheRadius) {
  std::mt19937_64 rng = flip_test::seededRng(4);
  std::vector<Trajectory> storage;
  storage.reserve(40);
  std::vector<Neighbor> neighbors;
  for (int i = 0; i < 40; ++i) {
    storage.push_back(
        moving(flip_test::randomPoint(rng, 10.0), flip_test::randomPoint(rng, 1.5), 0.0));
    neighbors.push_back({i, &storage.back()});
  }
  SwarmPredictor s;
  s.build(neighbors, 0.5, 6.0, PredictionRule{});
  ASSERT_EQ(s.usableCount(), 40);
  for (int trial = 0; trial < 200; ++trial) {
    const double t = flip_test::uniform(rng, 0.5, 6.0);
    const Eigen::Vector3d p = flip_test::randomPoint(rng, 10.0);
    const double radius = flip_test::uniform(rng, 0.5, 4.0);
    const std::map<int, double> got = visited(s, t, p, radius);
    for (int i = 0; i < 40; ++i) {
      const bool within = (storage[i].positionAt(t) - p).norm() <= radius;
      // Everything within the radius is visited (the table only culls what cannot be near).
      if (within) {
        EXPECT_EQ(got.count(i), 1u) << "trial " << trial << " agent " << i;
      }
    }
  }
}

TEST(SwarmPredictorTest, KeepNearCullsNeighboursFarFromTheGuessButTheFinalCheckSeesThemAll) {
  const Trajectory near = moving(Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(1, 0, 0), 0.0);
  const Trajectory far = moving(Eigen::Vector3d(0, 30, 2), Eigen::Vector3d(1, 0, 0), 0.0);
  const Trajectory crossing = moving(Eigen::Vector3d(5, -10, 2), Eigen::Vector3d(0, 2, 0), 0.0);
  const std::vector<Neighbor> neighbors{{0, &near}, {1, &far}, {2, &crossing}};
  SwarmPredictor s;
  s.build(neighbors, 0.0, 8.0, PredictionRule{});
  s.keepNear(moving(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 0), 0.0), 3.0);
  EXPECT_EQ(s.nearCount(), 2);  // near and crossing (which meets the guess around t = 5)
  EXPECT_EQ(visited(s, 2.0, Eigen::Vector3d(2, 30, 2), 1.0).count(1), 0u);
  EXPECT_EQ(visited(s, 2.0, Eigen::Vector3d(2, 30, 2), 1.0, /*include_far=*/true).count(1), 1u);
  EXPECT_EQ(visited(s, 5.0, Eigen::Vector3d(5, 0, 2), 1.0).count(2), 1u);
}

TEST(SwarmPredictorTest, AStaleNeighbourIsKeptWhereItsTrajectoryEndsWithItsMargin) {
  PredictionRule rule;  // stale after 3 s; a margin from 1.5 s, 0.3 m per s, at most 0.6 m
  // Last heard 8 s before the planning time: its trajectory ended 3 s ago at x = 5.
  const Trajectory old = moving(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 0), 2.0, 5.0);
  const Trajectory fresh = moving(Eigen::Vector3d(0, 5, 2), Eigen::Vector3d(1, 0, 0), 9.5);
  const std::vector<Neighbor> neighbors{{0, &old}, {1, &fresh}};
  SwarmPredictor s;
  s.build(neighbors, 10.0, 14.0, rule);
  EXPECT_EQ(s.usableCount(), 2);
  EXPECT_EQ(s.staleCount(), 1);
  EXPECT_NEAR(s.maxMargin(), 0.6, 1e-12);
  bool seen = false;
  s.forEachNear(12.0, Eigen::Vector3d(5.5, 0, 2),
                0.1,  // 0.5 m away: outside 0.1 m, inside 0.1 + 0.6
                [&](int slot, const Eigen::Vector3d& q, const Eigen::Vector3d& v, double margin) {
                  if (slot != 0) return;
                  seen = true;
                  EXPECT_LT((q - Eigen::Vector3d(5, 0, 2)).norm(), 1e-12);  // held at its end
                  EXPECT_EQ(v, Eigen::Vector3d::Zero());
                  EXPECT_NEAR(margin, 0.6, 1e-12);
                });
  EXPECT_TRUE(seen);
  EXPECT_EQ(visited(s, 12.0, Eigen::Vector3d(2.5, 5, 2), 0.5)[1], 0.0);  // fresh: no margin
}

TEST(SwarmPredictorTest, NullAndInvalidTrajectoriesAreSkipped) {
  const Trajectory ok = moving(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  const Trajectory empty;
  const std::vector<Neighbor> neighbors{{0, nullptr}, {1, &empty}, {2, &ok}};
  SwarmPredictor s;
  s.build(neighbors, 0.0, 2.0, PredictionRule{});
  EXPECT_EQ(s.usableCount(), 1);
}

}  // namespace
}  // namespace flip::planning
