#include "flip/planning/path_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace flip::planning {
namespace {

// Vertical cylinders (infinite height) as an exact signed distance field.
class CylinderField final : public DistanceField {
 public:
  void add(double x, double y, double r) { cylinders_.push_back({x, y, r}); }
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const override {
    double best = 1e3;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const auto& c : cylinders_) {
      const Eigen::Vector2d d(p.x() - c[0], p.y() - c[1]);
      const double dist = d.norm() - c[2];
      if (dist < best) {
        best = dist;
        g << d.normalized(), 0.0;
      }
    }
    if (grad) *grad = g;
    return best;
  }

 private:
  std::vector<std::array<double, 3>> cylinders_;
};

double pathLength(const std::vector<Eigen::Vector3d>& pts) {
  double len = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

TEST(PathSearchTest, ReturnsTheStraightLineWhenClear) {
  CylinderField field;
  field.add(0.0, 5.0, 0.5);
  PathSearch search;
  const auto r = search.search(field, {0, 0, 1}, {6, 0, 1});
  EXPECT_EQ(r.status, PathStatus::kStraightLine);
  ASSERT_EQ(r.points.size(), 2u);
}

TEST(PathSearchTest, GoesAroundAPillarWithClearance) {
  CylinderField field;
  field.add(3.0, 0.0, 0.8);
  PathSearchParams params;
  PathSearch search(params);
  const Eigen::Vector3d start(0, 0, 1), goal(6, 0, 1);
  const auto r = search.search(field, start, goal);
  ASSERT_EQ(r.status, PathStatus::kOk) << toString(r.status);
  ASSERT_GE(r.points.size(), 3u);
  EXPECT_TRUE(r.points.front().isApprox(start));
  EXPECT_LT((r.points.back() - goal).norm(), 1e-9);
  for (size_t i = 1; i < r.points.size(); ++i) {
    EXPECT_TRUE(search.segmentClear(field, r.points[i - 1], r.points[i]));
  }
  // Shortcutting keeps it close to the geometric detour (about 2 * sqrt(3^2 + 1.2^2) = 6.5 m).
  EXPECT_LT(pathLength(r.points), 7.5);
}

TEST(PathSearchTest, MovesABlockedGoalToTheNearestFreeCell) {
  CylinderField field;
  field.add(6.0, 0.0, 0.5);
  PathSearch search;
  const auto r = search.search(field, {0, 0, 1}, {6, 0, 1});
  ASSERT_TRUE(r.status == PathStatus::kOk || r.status == PathStatus::kStraightLine)
      << toString(r.status);
  EXPECT_GE(field.distance(r.points.back(), nullptr), PathSearchParams{}.clearance_m);
  EXPECT_LT((r.points.back() - Eigen::Vector3d(6, 0, 1)).norm(), 1.5);
}

TEST(PathSearchTest, ReportsNoPathWhenEnclosed) {
  CylinderField field;
  // A ring of pillars around the start, too tight to pass.
  for (int k = 0; k < 24; ++k) {
    const double a = 2.0 * M_PI * k / 24.0;
    field.add(2.0 * std::cos(a), 2.0 * std::sin(a), 0.45);
  }
  PathSearchParams params;
  params.margin_m = 3.0;
  PathSearch search(params);
  const auto r = search.search(field, {0, 0, 1}, {6, 0, 1});
  EXPECT_TRUE(r.status == PathStatus::kNoPath || r.status == PathStatus::kTooManyExpansions)
      << toString(r.status);
}

TEST(PathSearchTest, RejectsNonFiniteInput) {
  CylinderField field;
  PathSearch search;
  const auto r = search.search(field, {NAN, 0, 1}, {6, 0, 1});
  EXPECT_EQ(r.status, PathStatus::kInvalidInput);
}

}  // namespace
}  // namespace flip::planning
