// The maximum consistent set of laplacian_clique: scaled formations pass whole, displaced agents
// are rejected, the exact search is a maximum clique (checked by brute force), and the limits.
#include "flip/planning/consistency_clique.hpp"

#include "flip/planning/formations.hpp"
#include "flip_test/seeded_random.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace flip::planning {
namespace {

Eigen::Matrix3Xd cube(int agents) {
  FormationSpec spec;
  spec.agents = agents;
  spec.spacing_m = 1.8;
  return makeFormation(spec).value();
}

Eigen::Matrix3Xd moved(const Eigen::Matrix3Xd& p, double scale) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  return ((scale * r * p).colwise() + Eigen::Vector3d(30.0, -4.0, 2.5)).eval();
}

TEST(ConsistencyCliqueTest, KeepsEveryAgentOfAMovedAndScaledFormation) {
  const Eigen::Matrix3Xd desired = cube(19);
  const ConsistentSet set = maxConsistentSet(moved(desired, 1.4), desired, ConsistencyParams{});
  EXPECT_EQ(set.status, ConsistencyStatus::kExact);
  EXPECT_EQ(set.members.size(), 19u);
  EXPECT_NEAR(set.scale, 1.4, 1e-9);
  EXPECT_EQ(set.consistent_pairs, 19 * 18 / 2);
}

TEST(ConsistencyCliqueTest, RejectsDisplacedAgents) {
  const Eigen::Matrix3Xd desired = cube(19);
  Eigen::Matrix3Xd actual = moved(desired, 1.0);
  actual.col(4) += Eigen::Vector3d(2.0, 0.0, 0.0);  // a drifting agent
  actual.col(11) = actual.col(2);                   // one that left its place for another's
  actual.col(11).z() += 0.5;
  std::mt19937_64 rng = flip_test::seededRng(3);
  for (int k = 0; k < 19; ++k) actual.col(k) += 0.03 * flip_test::randomPoint(rng, 1.0);
  const ConsistentSet set = maxConsistentSet(actual, desired, ConsistencyParams{});
  EXPECT_EQ(set.status, ConsistencyStatus::kExact);
  ASSERT_EQ(set.members.size(), 17u);
  for (const int m : set.members) {
    EXPECT_NE(m, 4);
    EXPECT_NE(m, 11);
  }
  EXPECT_NEAR(set.scale, 1.0, 0.05);
}

// Brute force: the largest subset whose pairs are all consistent.
int largestClique(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired, double scale,
                  double tolerance) {
  const int n = static_cast<int>(actual.cols());
  int best = 0;
  for (std::uint32_t subset = 1; subset < (1U << n); ++subset) {
    const int size = std::popcount(subset);
    if (size <= best) continue;
    bool clique = true;
    for (int i = 0; i < n && clique; ++i) {
      for (int j = i + 1; j < n && clique; ++j) {
        if (!((subset >> i) & 1U) || !((subset >> j) & 1U)) continue;
        const double d = (actual.col(i) - actual.col(j)).norm();
        const double dd = (desired.col(i) - desired.col(j)).norm();
        clique = std::abs(d - scale * dd) <= tolerance;
      }
    }
    if (clique) best = size;
  }
  return best;
}

TEST(ConsistencyCliqueTest, TheExactSearchFindsAMaximumClique) {
  std::mt19937_64 rng = flip_test::seededRng(21);
  const Eigen::Matrix3Xd desired = cube(12);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3Xd actual = desired;
    for (int k = 0; k < 12; ++k) actual.col(k) += 0.4 * flip_test::randomPoint(rng, 1.0);
    ConsistencyParams params;
    const ConsistentSet exact = maxConsistentSet(actual, desired, params);
    ASSERT_EQ(exact.status, ConsistencyStatus::kExact);
    EXPECT_EQ(static_cast<int>(exact.members.size()),
              largestClique(actual, desired, exact.scale, params.tolerance_m))
        << "trial " << trial;
    params.exact_max_agents = 0;
    const ConsistentSet greedy = maxConsistentSet(actual, desired, params);
    EXPECT_EQ(greedy.status, ConsistencyStatus::kGreedy);
    EXPECT_GE(exact.members.size(), greedy.members.size());
    EXPECT_GE(greedy.members.size(), 1u);
  }
}

TEST(ConsistencyCliqueTest, ABranchBudgetReturnsTheBestCliqueFound) {
  const Eigen::Matrix3Xd desired = cube(19);
  Eigen::Matrix3Xd actual = moved(desired, 1.0);
  actual.col(0) += Eigen::Vector3d(0.0, 3.0, 0.0);
  ConsistencyParams params;
  params.max_branches = 1;
  const ConsistentSet set = maxConsistentSet(actual, desired, params);
  EXPECT_EQ(set.status, ConsistencyStatus::kGreedy);
  EXPECT_EQ(set.members.size(), 18u);  // the greedy answer, already the best
}

TEST(ConsistencyCliqueTest, KeepsEveryAgentWhenThereIsNothingToTest) {
  const Eigen::Matrix3Xd desired = cube(2);
  EXPECT_EQ(maxConsistentSet(desired, desired, {}).status, ConsistencyStatus::kTooFew);
  EXPECT_EQ(maxConsistentSet(desired, desired, {}).members.size(), 2u);
  const Eigen::Matrix3Xd five = cube(5);
  EXPECT_EQ(maxConsistentSet(five, desired, {}).status, ConsistencyStatus::kBadInput);
  Eigen::Matrix3Xd nan = five;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(maxConsistentSet(nan, five, {}).status, ConsistencyStatus::kBadInput);
  Eigen::Matrix3Xd doubled = five;
  doubled.col(1) = doubled.col(0);
  const ConsistentSet bad = maxConsistentSet(five, doubled, {});
  EXPECT_EQ(bad.status, ConsistencyStatus::kBadInput);
  EXPECT_EQ(bad.members.size(), 5u);
}

}  // namespace
}  // namespace flip::planning
