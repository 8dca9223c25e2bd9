// Tests for the desired formation shapes: counts, centring, spacing, determinism and bad specs.
#include "flip/planning/formations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

namespace flip::planning {
namespace {

Eigen::Matrix3Xd make(FormationShape shape, int agents, double spacing = FormationSpec{}.spacing_m,
                      std::uint64_t seed = 0) {
  FormationSpec spec;
  spec.shape = shape;
  spec.agents = agents;
  spec.spacing_m = spacing;
  spec.seed = seed;
  Result<Eigen::Matrix3Xd> r = makeFormation(spec);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r.value() : Eigen::Matrix3Xd();
}

std::string errorOf(const FormationSpec& spec) {
  const Result<Eigen::Matrix3Xd> r = makeFormation(spec);
  return r.ok() ? std::string("<no error>") : r.error().message;
}

// The generated shapes and agent counts every test below walks over.
std::vector<std::pair<FormationShape, std::vector<int>>> generatedCases() {
  return {{FormationShape::kCube, {1, 2, 5, 8, 9, 20, 27, 64, 100}},
          {FormationShape::kHeart, {3, 4, 5, 8, 20, 21, 120}},
          {FormationShape::kCone, {4, 5, 7, 20, 21, 64, 120}},
          {FormationShape::kRandom, {1, 2, 3, 20, 100}},
          {FormationShape::kRectangle, {4, 6, 20, 40}},
          {FormationShape::kRocket, {120}}};
}

TEST(FormationsTest, EveryShapeHasTheRequestedCountAndIsCentred) {
  for (const auto& [shape, counts] : generatedCases()) {
    for (const int n : counts) {
      const Eigen::Matrix3Xd p = make(shape, n);
      ASSERT_EQ(p.cols(), n) << toString(shape);
      EXPECT_TRUE(p.allFinite()) << toString(shape) << " n=" << n;
      EXPECT_LT(p.rowwise().mean().norm(), 1e-9) << toString(shape) << " n=" << n;
    }
  }
}

TEST(FormationsTest, AgentsAreAtLeast1p2MetresApartAtTheDefaultSpacing) {
  for (const auto& [shape, counts] : generatedCases()) {
    for (const int n : counts) {
      if (n < 2) continue;
      EXPECT_GE(minPairwiseDistance(make(shape, n)), 1.2) << toString(shape) << " n=" << n;
    }
  }
}

TEST(FormationsTest, ClosestPairIsExactlyTheSpacingForDeterministicShapes) {
  for (const double spacing : {0.7, 1.5, 4.0}) {
    for (const auto& [shape, counts] : generatedCases()) {
      for (const int n : counts) {
        if (n < 2) continue;
        const double closest = minPairwiseDistance(make(shape, n, spacing, 3));
        if (shape == FormationShape::kRandom) {
          EXPECT_GE(closest, spacing) << "n=" << n;
        } else {
          EXPECT_NEAR(closest, spacing, 1e-9 * spacing) << toString(shape) << " n=" << n;
        }
      }
    }
  }
}

TEST(FormationsTest, CubeOfTwentyIsTheCornersThenTheEdgeMidpoints) {
  const double d = 1.5;
  const Eigen::Matrix3Xd p = make(FormationShape::kCube, 20, d);
  for (int i = 0; i < 20; ++i) {
    int at_extreme = 0;
    for (int c = 0; c < 3; ++c) {
      const double v = std::abs(p(c, i));
      ASSERT_TRUE(std::abs(v - d) < 1e-12 || v < 1e-12) << "slot " << i;
      at_extreme += v > 0.5 * d ? 1 : 0;
    }
    EXPECT_EQ(at_extreme, i < 8 ? 3 : 2) << "slot " << i;
  }
}

TEST(FormationsTest, CubeFillsTheSmallestLatticeCornersFirst) {
  const double d = 2.0;
  // N = 9 needs k = 3: eight corners, then the first edge midpoint (lowest lattice index).
  const Eigen::Matrix3Xd p = make(FormationShape::kCube, 9, d);
  const Eigen::Vector3d uncentre = -p.leftCols(8).rowwise().mean();  // the corners' centre is 0
  const Eigen::Vector3d ninth = p.col(8) + uncentre;
  EXPECT_NEAR((ninth - Eigen::Vector3d(0.0, -d, -d)).norm(), 0.0, 1e-12);
  // N = 8 is exactly the 2x2x2 lattice.
  const Eigen::Matrix3Xd q = make(FormationShape::kCube, 8, d);
  EXPECT_NEAR((q.rowwise().maxCoeff() - q.rowwise().minCoeff()).maxCoeff(), d, 1e-12);
}

TEST(FormationsTest, HeartIsPlanarAndMirrorSymmetricForEvenCounts) {
  const Eigen::Matrix3Xd p = make(FormationShape::kHeart, 20);
  EXPECT_LT(p.row(2).cwiseAbs().maxCoeff(), 1e-12);
  // Every point has its mirror image in x among the others.
  for (int i = 0; i < p.cols(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < p.cols(); ++j) {
      best = std::min(best, (p.col(j) - Eigen::Vector3d(-p(0, i), p(1, i), 0.0)).norm());
    }
    EXPECT_LT(best, 1e-9) << "slot " << i;
  }
  // Slot 0 is the dent on the axis, above the tip (slot 10).
  EXPECT_NEAR(p(0, 0), 0.0, 1e-12);
  EXPECT_GT(p(1, 0), p(1, 10));
}

TEST(FormationsTest, ConePointsLieOnOneConeBelowTheApex) {
  const Eigen::Matrix3Xd p = make(FormationShape::kCone, 20);
  const Eigen::Vector3d apex = p.col(0);
  const double tan_half_angle = std::tan(std::numbers::pi / 6.0);
  for (int i = 1; i < p.cols(); ++i) {
    const Eigen::Vector3d v = p.col(i) - apex;
    ASSERT_LT(v.z(), -1e-6) << "slot " << i;
    EXPECT_NEAR(v.head<2>().norm() / -v.z(), tan_half_angle, 1e-9) << "slot " << i;
  }
  // Three-dimensional: the points do not all share one height.
  EXPECT_GT(p.row(2).maxCoeff() - p.row(2).minCoeff(), 1.0);
}

TEST(FormationsTest, RandomIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  const Eigen::Matrix3Xd a = make(FormationShape::kRandom, 50, 1.5, 7);
  const Eigen::Matrix3Xd b = make(FormationShape::kRandom, 50, 1.5, 7);
  const Eigen::Matrix3Xd c = make(FormationShape::kRandom, 50, 1.5, 8);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 0.1);
  // Fills the whole box in three dimensions.
  const Eigen::Vector3d extent = a.rowwise().maxCoeff() - a.rowwise().minCoeff();
  EXPECT_GT(extent.minCoeff(), 3.0 * 1.5);
}

TEST(FormationsTest, RectangleIsThePapersThirteenAndAHalfByOneAndAHalfMetres) {
  const Eigen::Matrix3Xd p = make(FormationShape::kRectangle, 20);
  const Eigen::Vector3d extent = p.rowwise().maxCoeff() - p.rowwise().minCoeff();
  EXPECT_NEAR(extent.x(), 13.5, 1e-12);
  EXPECT_NEAR(extent.y(), 1.5, 1e-12);
  EXPECT_NEAR(extent.z(), 0.0, 1e-12);
  std::map<long, int> per_edge;
  for (int i = 0; i < 20; ++i) ++per_edge[std::lround(p(1, i) * 100.0)];
  ASSERT_EQ(per_edge.size(), 2u);
  for (const auto& [y, count] : per_edge) EXPECT_EQ(count, 10) << "edge y=" << y / 100.0;
  // Neighbours along a long edge are 1.5 m apart.
  for (int i = 0; i + 1 < 10; ++i) EXPECT_NEAR((p.col(i + 1) - p.col(i)).norm(), 1.5, 1e-12);
}

TEST(FormationsTest, RocketHasANoseBodyAndFins) {
  const Eigen::Matrix3Xd p = make(FormationShape::kRocket, 120);
  const Eigen::Vector3d extent = p.rowwise().maxCoeff() - p.rowwise().minCoeff();
  // Long axis along x; the fins make it as wide in y as in z.
  EXPECT_GT(extent.x(), extent.y());
  EXPECT_NEAR(extent.y(), extent.z(), 1e-9);
  // The tip is the single most forward agent and sits on the axis.
  Eigen::Index tip = 0;
  p.row(0).maxCoeff(&tip);
  int at_front = 0;
  for (int i = 0; i < 120; ++i) at_front += p(0, i) > p(0, tip) - 1e-9 ? 1 : 0;
  EXPECT_EQ(at_front, 1);
  const Eigen::Vector2d axis(p.row(1).mean(), p.row(2).mean());  // every ring is centred on it
  EXPECT_NEAR((p.block<2, 1>(1, tip) - axis).norm(), 0.0, 1e-9);
  // Fins reach farther from the axis than the body ring.
  double widest = 0.0;
  for (int i = 0; i < 120; ++i) widest = std::max(widest, (p.block<2, 1>(1, i) - axis).norm());
  EXPECT_GT(widest, 2.0 * 1.5 / (2.0 * std::sin(std::numbers::pi / 8.0)));
}

TEST(FormationsTest, ExplicitPointsAreCentredCopies) {
  FormationSpec spec;
  spec.shape = FormationShape::kExplicit;
  spec.agents = 0;
  spec.points.resize(3, 4);
  spec.points << 0, 2, 0, 0,  //
      0, 0, 2, 0,             //
      5, 5, 5, 7;
  const Result<Eigen::Matrix3Xd> r = makeFormation(spec);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Eigen::Vector3d centre = spec.points.rowwise().mean();
  EXPECT_NEAR((r.value() - (spec.points.colwise() - centre)).norm(), 0.0, 1e-12);
  spec.agents = 4;
  EXPECT_TRUE(makeFormation(spec).ok());
}

TEST(FormationsTest, RejectsBadExplicitPointsWithTheirIndex) {
  FormationSpec spec;
  spec.shape = FormationShape::kExplicit;
  spec.agents = 0;
  EXPECT_NE(errorOf(spec).find("empty"), std::string::npos) << errorOf(spec);
  spec.points = Eigen::Matrix3Xd::Random(3, 5) * 10.0;
  spec.agents = 6;
  EXPECT_NE(errorOf(spec).find("does not match 5 points"), std::string::npos) << errorOf(spec);
  spec.agents = 0;
  spec.points(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(errorOf(spec).find("points[3]: not finite"), std::string::npos) << errorOf(spec);
  spec.points(1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_NE(errorOf(spec).find("points[3]: not finite"), std::string::npos) << errorOf(spec);
  spec.points.col(3) = spec.points.col(1);
  EXPECT_NE(errorOf(spec).find("points[1] and points[3]: duplicated"), std::string::npos)
      << errorOf(spec);
}

TEST(FormationsTest, RejectsBadSpacing) {
  for (const double spacing :
       {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(), 2.0 * kMaxFormationSpacing}) {
    FormationSpec spec;
    spec.spacing_m = spacing;
    const std::string message = errorOf(spec);
    EXPECT_NE(message.find("formation(cube): spacing_m"), std::string::npos) << message;
  }
}

TEST(FormationsTest, RejectsCountsTheShapeCannotTake) {
  const std::vector<std::pair<FormationShape, int>> bad = {
      {FormationShape::kCube, 0},
      {FormationShape::kRandom, -3},
      {FormationShape::kHeart, 2},
      {FormationShape::kCone, 3},
      {FormationShape::kRectangle, 2},
      {FormationShape::kRectangle, 21},
      {FormationShape::kRocket, 20},
      {FormationShape::kRocket, 121},
      {FormationShape::kCube, kMaxFormationAgents + 1}};
  for (const auto& [shape, n] : bad) {
    FormationSpec spec;
    spec.shape = shape;
    spec.agents = n;
    const std::string message = errorOf(spec);
    EXPECT_NE(message.find(std::string("formation(") + toString(shape) + "): agents"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(std::to_string(n)), std::string::npos) << message;
  }
}

TEST(FormationsTest, ShapeNamesRoundTripAndUnknownNamesAreListed) {
  for (const FormationShape shape :
       {FormationShape::kCube, FormationShape::kHeart, FormationShape::kCone,
        FormationShape::kRandom, FormationShape::kRectangle, FormationShape::kRocket,
        FormationShape::kExplicit}) {
    const Result<FormationShape> parsed = shapeFromName(toString(shape));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(parsed.value(), shape);
  }
  const Result<FormationShape> bad = shapeFromName("Cube");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'Cube'"), std::string::npos);
  EXPECT_NE(bad.error().message.find("rectangle"), std::string::npos);
  EXPECT_FALSE(shapeFromName("").ok());
}

TEST(FormationsTest, MinPairwiseDistanceFindsTheClosestPair) {
  Eigen::Matrix3Xd p(3, 4);
  p << 0, 3, 0, 10,  //
      0, 0, 4, 10,   //
      0, 0, 0, 10.5;
  EXPECT_DOUBLE_EQ(minPairwiseDistance(p), 3.0);
  EXPECT_TRUE(std::isinf(minPairwiseDistance(p.leftCols(1))));
}

}  // namespace
}  // namespace flip::planning
