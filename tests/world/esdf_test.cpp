// Tests of the signed ESDF: the 1D transform, distances against brute force, sign inside
// obstacles, the analytic gradient against finite differences, floor, ceiling and clamping.
#include "flip/world/esdf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "flip/world/forest.hpp"
#include "flip_test/gradient_check.hpp"

namespace flip::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Aabb> occupiedBoxes(const octomap::OcTree& tree) {
  std::vector<Aabb> boxes;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    boxes.push_back(Aabb{c.array() - 0.5 * it.getSize(), c.array() + 0.5 * it.getSize()});
  }
  return boxes;
}

double bruteForceDistance(const std::vector<Aabb>& boxes, const Eigen::Vector3d& p) {
  double best = kInf;
  for (const Aabb& b : boxes) best = std::min(best, b.distance(p));
  return best;
}

struct ForestFixture {
  std::shared_ptr<octomap::OcTree> tree;
  EsdfParams params;
};

ForestFixture smallForest() {
  ForestParams fp;
  fp.region = Aabb{Eigen::Vector3d(-3.0, -3.0, 0.0), Eigen::Vector3d(3.0, 3.0, 2.0)};
  fp.cylinder_count = 8;
  fp.ring_count = 2;
  fp.ring_center_z_min_m = 0.8;
  fp.ring_center_z_max_m = 1.2;
  fp.seed = 17;
  ForestFixture f;
  f.tree = generateForest(fp).tree;
  f.params.bounds = Aabb{Eigen::Vector3d(-4.0, -4.0, -1.0), Eigen::Vector3d(4.0, 4.0, 3.0)};
  f.params.resolution_m = 0.1;
  f.params.floor_enabled = false;
  return f;
}

Eigen::Vector3d randomPoint(std::mt19937_64& rng, const Aabb& box) {
  const Eigen::Vector3d u = flip_test::randomVector(rng, 3, 0.0, 1.0);
  return box.min + u.cwiseProduct(box.extent());
}

TEST(EsdfTest, SquaredTransform1dMatchesBruteForce) {
  auto rng = flip_test::seededRng(3);
  std::uniform_real_distribution<double> value(0.0, 30.0);
  std::bernoulli_distribution site(0.2);
  const int n = 64;
  std::vector<double> f(n), out(n), z(n + 1);
  std::vector<int> v(n);
  for (int trial = 0; trial < 50; ++trial) {
    for (double& x : f) x = site(rng) ? value(rng) : kInf;
    squaredDistanceTransform1d(f.data(), n, out.data(), v.data(), z.data());
    for (int q = 0; q < n; ++q) {
      double best = kInf;
      for (int p = 0; p < n; ++p) best = std::min(best, (q - p) * double(q - p) + f[p]);
      ASSERT_DOUBLE_EQ(out[q], best) << "trial " << trial << " q " << q;
    }
  }
  std::fill(f.begin(), f.end(), kInf);
  squaredDistanceTransform1d(f.data(), n, out.data(), v.data(), z.data());
  EXPECT_TRUE(std::isinf(out[0]) && std::isinf(out[n - 1]));
}

TEST(EsdfTest, MatchesBruteForceDistanceOnRandomFreePoints) {
  const ForestFixture f = smallForest();
  const EsdfBuild build = EsdfMap::build(*f.tree, f.params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  const std::vector<Aabb> boxes = occupiedBoxes(*f.tree);
  ASSERT_GT(boxes.size(), 50u);
  auto rng = flip_test::seededRng(5);
  const Aabb inner = f.params.bounds.inflated(-0.2);
  double min_error = 0.0, max_error = 0.0, sum_abs_error = 0.0;
  int checked = 0;
  while (checked < 400) {
    const Eigen::Vector3d p = randomPoint(rng, inner);
    const double truth = bruteForceDistance(boxes, p);
    if (truth <= 0.0) continue;
    const double error = build.map->distance(p, nullptr) - truth;
    min_error = std::min(min_error, error);
    max_error = std::max(max_error, error);
    sum_abs_error += std::abs(error);
    ++checked;
  }
  // At cell centres the stored value exceeds the distance to the leaf union by 0 to
  // (sqrt(3) - 1) / 2 = 0.37 cells (centre-to-centre distance minus half a cell, against a cube
  // seen along a diagonal); trilinear interpolation adds a little either way near medial ridges.
  const double res = f.params.resolution_m;
  EXPECT_LT(max_error, 0.45 * res);
  EXPECT_GT(min_error, -0.25 * res);
  EXPECT_LT(sum_abs_error / checked, 0.25 * res);
}

TEST(EsdfTest, CoarserGridStaysWithinOneCellOfBruteForce) {
  ForestFixture f = smallForest();
  f.params.resolution_m = 0.2;
  const EsdfBuild build = EsdfMap::build(*f.tree, f.params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  const std::vector<Aabb> boxes = occupiedBoxes(*f.tree);
  auto rng = flip_test::seededRng(6);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = randomPoint(rng, f.params.bounds.inflated(-0.3));
    const double truth = bruteForceDistance(boxes, p);
    if (truth <= 0.0) continue;
    ASSERT_NEAR(build.map->distance(p, nullptr), truth, f.params.resolution_m) << p.transpose();
  }
}

TEST(EsdfTest, IsNegativeInsideObstaclesWithGradientOutward) {
  ObstacleSet set;
  set.boxes.push_back(Aabb{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(2.0, 2.0, 2.0)});
  const Aabb clip{Eigen::Vector3d(-3, -3, -3), Eigen::Vector3d(5, 5, 5)};
  const auto tree = rasterize(set, 0.1, clip);
  EsdfParams params;
  params.bounds = Aabb{Eigen::Vector3d(-1.0, -1.0, -1.0), Eigen::Vector3d(3.0, 3.0, 3.0)};
  params.resolution_m = 0.1;
  params.floor_enabled = false;
  const EsdfBuild build = EsdfMap::build(*tree, params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  auto rng = flip_test::seededRng(8);
  const Aabb inside{Eigen::Vector3d::Constant(0.15), Eigen::Vector3d::Constant(1.85)};
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = randomPoint(rng, inside);
    // Distances to the six faces; the outward normal of face f is -e_f (low) or +e_f (high).
    std::array<std::pair<double, Eigen::Vector3d>, 6> faces;
    for (int a = 0; a < 3; ++a) {
      faces[2 * a] = {p[a], -Eigen::Vector3d::Unit(a)};
      faces[2 * a + 1] = {2.0 - p[a], Eigen::Vector3d::Unit(a)};
    }
    std::sort(faces.begin(), faces.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    Eigen::Vector3d grad;
    const double d = build.map->distance(p, &grad);
    EXPECT_LT(d, 0.0);
    EXPECT_NEAR(d, -faces[0].first, 0.5 * params.resolution_m) << p.transpose();
    if (faces[1].first - faces[0].first > 0.3) {  // away from the medial planes
      EXPECT_GT(grad.dot(faces[0].second), 0.9) << p.transpose() << " grad " << grad.transpose();
    }
  }
  EXPECT_GT(build.occupied_cells, 7000u);
}

TEST(EsdfTest, GradientMatchesFiniteDifferencesAwayFromCellFaces) {
  const ForestFixture f = smallForest();
  const EsdfBuild build = EsdfMap::build(*f.tree, f.params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  const EsdfMap& map = *build.map;
  auto rng = flip_test::seededRng(9);
  const auto field = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    Eigen::Vector3d grad;
    const double d = map.distance(x.head<3>(), &grad);
    g = grad;
    return d;
  };
  int checked = 0;
  while (checked < 300) {
    const Eigen::Vector3d p = randomPoint(rng, f.params.bounds.inflated(-0.2));
    const Eigen::Vector3d u =
        (p - map.origin()) / map.resolution() - Eigen::Vector3d::Constant(0.5);
    const Eigen::Vector3d frac = u - u.array().floor().matrix();
    if ((frac.array() < 1e-3).any() || (frac.array() > 1.0 - 1e-3).any()) continue;
    const flip_test::GradientCheck check = flip_test::checkGradient(field, p, 1e-6, 1.0);
    ASSERT_LT(check.max_abs_error, 1e-6) << check.describe() << " at " << p.transpose();
    ++checked;
  }
}

TEST(EsdfTest, FloorAndCeilingAreObstacles) {
  octomap::OcTree empty(0.1);
  EsdfParams params;
  params.bounds = Aabb{Eigen::Vector3d(-1.0, -1.0, 0.0), Eigen::Vector3d(1.0, 1.0, 3.0)};
  params.resolution_m = 0.1;
  params.floor_enabled = true;
  params.floor_z_m = 0.0;
  params.ceiling_enabled = true;
  params.ceiling_z_m = 3.0;
  const EsdfBuild build = EsdfMap::build(empty, params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  const EsdfMap& map = *build.map;
  EXPECT_EQ(map.size().z(), 32);  // one extra layer below the floor and one above the ceiling
  Eigen::Vector3d grad;
  EXPECT_NEAR(map.distance(Eigen::Vector3d(0.3, 0.2, 1.0), &grad), 1.0, 1e-5);
  EXPECT_NEAR((grad - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-5);
  EXPECT_NEAR(map.distance(Eigen::Vector3d(0.3, 0.2, 2.6), &grad), 0.4, 1e-5);
  EXPECT_NEAR((grad + Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-5);
  EXPECT_LT(map.distance(Eigen::Vector3d(0.0, 0.0, -0.05), &grad), 0.0);
  EXPECT_GT(grad.z(), 0.5);
  EXPECT_LT(map.distance(Eigen::Vector3d(0.0, 0.0, 3.05), &grad), 0.0);
  EXPECT_LT(grad.z(), -0.5);
}

TEST(EsdfTest, ClampsQueriesOutsideTheGrid) {
  const ForestFixture f = smallForest();
  const EsdfBuild build = EsdfMap::build(*f.tree, f.params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  const EsdfMap& map = *build.map;
  const Eigen::Vector3d last_centre = map.cellCenter(map.size().x() - 1, 10, 12);
  Eigen::Vector3d g_in, g_out;
  const double inside = map.distance(last_centre, &g_in);
  const double outside = map.distance(last_centre + Eigen::Vector3d(25.0, 0.0, 0.0), &g_out);
  EXPECT_DOUBLE_EQ(outside, inside);
  EXPECT_DOUBLE_EQ(inside, map.cellValue(map.size().x() - 1, 10, 12));
  EXPECT_EQ(g_out, g_in);
}

TEST(EsdfTest, EmptyMapIsFarEverywhere) {
  octomap::OcTree empty(0.1);
  EsdfParams params;
  params.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};
  params.floor_enabled = false;
  const EsdfBuild build = EsdfMap::build(empty, params);
  ASSERT_EQ(build.status, EsdfStatus::kOk);
  EXPECT_EQ(build.occupied_cells, 0u);
  EXPECT_GT(build.map->distance(Eigen::Vector3d(0.5, 0.5, 0.5), nullptr), 100.0);
}

TEST(EsdfTest, RejectsBadParamsAndHugeGrids) {
  octomap::OcTree empty(0.1);
  EsdfParams bad;
  bad.resolution_m = -0.1;
  EXPECT_EQ(EsdfMap::build(empty, bad).status, EsdfStatus::kInvalidParams);
  bad = EsdfParams{};
  bad.bounds.max.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EsdfMap::build(empty, bad).status, EsdfStatus::kInvalidParams);
  bad = EsdfParams{};
  bad.ceiling_enabled = true;
  bad.ceiling_z_m = bad.floor_z_m;
  EXPECT_EQ(EsdfMap::build(empty, bad).status, EsdfStatus::kInvalidParams);
  EsdfParams huge;
  huge.resolution_m = 1e-4;
  const EsdfBuild build = EsdfMap::build(empty, huge);
  EXPECT_EQ(build.status, EsdfStatus::kTooLarge);
  EXPECT_EQ(build.map, nullptr);
}

TEST(EsdfTest, NonFiniteQueryReturnsNaN) {
  const ForestFixture f = smallForest();
  const EsdfBuild build = EsdfMap::build(*f.tree, f.params);
  Eigen::Vector3d grad = Eigen::Vector3d::Ones();
  EXPECT_TRUE(std::isnan(build.map->distance(Eigen::Vector3d(0.0, std::nan(""), 1.0), &grad)));
  EXPECT_EQ(grad, Eigen::Vector3d::Zero());
}

TEST(EsdfTest, StoresFourBytesPerCell) {
  const ForestFixture f = smallForest();
  const EsdfBuild build = EsdfMap::build(*f.tree, f.params);
  const Eigen::Vector3i n = build.map->size();
  EXPECT_EQ(n, Eigen::Vector3i(80, 80, 40));
  EXPECT_EQ(build.map->memoryBytes(), static_cast<std::size_t>(n.prod()) * sizeof(float));
}

TEST(EsdfTest, BytesReadBackToTheSameFieldInPlaceAndBadBytesAreRefused) {
  const ForestFixture f = smallForest();
  const EsdfBuild built = EsdfMap::build(*f.tree, f.params);
  ASSERT_EQ(built.status, EsdfStatus::kOk);
  auto bytes = std::make_shared<std::vector<uint8_t>>(built.map->toBytes());
  auto view = EsdfMap::fromBytes(bytes->data(), bytes->size(), bytes);
  ASSERT_TRUE(view.ok()) << view.error().message;
  EXPECT_EQ((*view)->size(), built.map->size());
  EXPECT_EQ((*view)->memoryBytes(), built.map->memoryBytes());
  std::mt19937_64 rng(5);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p = randomPoint(rng, f.params.bounds);
    Eigen::Vector3d g_built;
    Eigen::Vector3d g_view;
    EXPECT_EQ((*view)->distance(p, &g_view), built.map->distance(p, &g_built));
    EXPECT_EQ(g_view, g_built);
  }
  EXPECT_FALSE(EsdfMap::fromBytes(bytes->data(), 10, bytes).ok());                 // no header
  EXPECT_FALSE(EsdfMap::fromBytes(bytes->data(), bytes->size() - 4, bytes).ok());  // cut short
  std::vector<uint8_t> other = *bytes;
  other[0] = 'X';
  EXPECT_FALSE(EsdfMap::fromBytes(other.data(), other.size(), nullptr).ok());  // not an ESDF
}

}  // namespace
}  // namespace flip::world
