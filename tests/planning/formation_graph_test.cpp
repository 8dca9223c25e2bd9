// The sparse formation graph of laplacian_sparse: fraction, contour, nearest neighbours,
// connectivity, determinism and bad input.
#include "flip/planning/formation_graph.hpp"

#include "flip/planning/formations.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <vector>

namespace flip::planning {
namespace {

Eigen::Matrix3Xd shape(FormationShape s, int agents = 20) {
  FormationSpec spec;
  spec.shape = s;
  spec.agents = agents;
  spec.seed = 3;
  return makeFormation(spec).value();
}

bool connected(const EdgeMask& mask) {
  const auto n = mask.rows();
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  std::vector<Eigen::Index> stack{0};
  seen[0] = true;
  while (!stack.empty()) {
    const Eigen::Index a = stack.back();
    stack.pop_back();
    for (Eigen::Index b = 0; b < n; ++b) {
      if (mask(a, b) != 0.0 && !seen[static_cast<std::size_t>(b)]) {
        seen[static_cast<std::size_t>(b)] = true;
        stack.push_back(b);
      }
    }
  }
  for (const bool s : seen) {
    if (!s) return false;
  }
  return true;
}

const std::vector<FormationShape> kShapes = {FormationShape::kCube, FormationShape::kHeart,
                                             FormationShape::kCone, FormationShape::kRandom,
                                             FormationShape::kRectangle};

TEST(FormationGraphTest, KeepsAboutThirtyPercentOfTheCubesEdges) {
  const FormationGraph g = sparseFormationGraph(shape(FormationShape::kCube), 0.3);
  ASSERT_EQ(g.status, FormationGraphStatus::kOk);
  EXPECT_EQ(g.target_edges, 57);  // ceil(0.3 * 190)
  EXPECT_TRUE(g.rigid);
  EXPECT_EQ(g.required_edges, 61);  // rigid in 3D takes 3 N - 6 = 54 at least
  EXPECT_EQ(g.edges, 61);           // 32 % of the complete graph's edges
  EXPECT_EQ(g.contour_agents, 8);   // the corners of the 3 x 3 x 3 lattice
  EXPECT_DOUBLE_EQ(g.mask.sum(), 2.0 * g.edges);
  EXPECT_TRUE(g.mask.isApprox(g.mask.transpose()));
  EXPECT_EQ(g.mask.diagonal().cwiseAbs().sum(), 0.0);
}

// Eigenvalues of the Hessian of f at the desired shape (central differences of the exact
// gradient): its zeros are the directions f cannot see.
Eigen::VectorXd hessianSpectrum(const Eigen::Matrix3Xd& desired, const EdgeMask& mask) {
  LaplacianDistance f;
  EXPECT_EQ(f.setDesired(desired, mask), LaplacianStatus::kOk);
  const auto n = desired.size();
  Eigen::MatrixXd h(n, n);
  const double step = 1e-5;
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Matrix3Xd plus = desired, minus = desired;
    plus.data()[k] += step;
    minus.data()[k] -= step;
    Eigen::Matrix3Xd gp, gm;
    f.evaluate(plus, &gp);
    f.evaluate(minus, &gm);
    const Eigen::Matrix3Xd column = (gp - gm) / (2.0 * step);
    h.col(k) = Eigen::Map<const Eigen::VectorXd>(column.data(), n);
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (h + h.transpose())).eigenvalues();
}

TEST(FormationGraphTest, TheSparseLaplacianSeesEveryShapeChangeOfASolidFormation) {
  // Only translation, rotation and scale (7 directions) leave f flat: the graph is rigid.
  for (const FormationShape s :
       {FormationShape::kCube, FormationShape::kCone, FormationShape::kRandom}) {
    const Eigen::Matrix3Xd p = shape(s);
    const FormationGraph g = sparseFormationGraph(p, 0.3);
    ASSERT_TRUE(g.rigid) << toString(s);
    const Eigen::VectorXd spectrum = hessianSpectrum(p, g.mask);
    const double largest = spectrum.maxCoeff();
    int flat = 0;
    for (Eigen::Index k = 0; k < spectrum.size(); ++k) flat += spectrum[k] < 1e-6 * largest;
    EXPECT_EQ(flat, 7) << toString(s);
  }
}

TEST(FormationGraphTest, OverItAnAgentsStrayCostsTenTimesWhatItDoesOverTheCompleteGraph) {
  // One agent 1 m off its place in the 20-agent cube (1.8 m): f rises by about 0.004 over the
  // complete graph and about ten times that over the sparse one (an agent has a few edges, not 19,
  // so each of them weighs more in its degree).
  FormationSpec spec;
  spec.spacing_m = 1.8;
  const Eigen::Matrix3Xd p = makeFormation(spec).value();
  const FormationGraph g = sparseFormationGraph(p, 0.3);
  double complete = 0.0, sparse = 0.0;
  for (Eigen::Index a = 0; a < p.cols(); ++a) {
    Eigen::Matrix3Xd moved = p;
    moved(0, a) += 1.0;
    complete += laplacianDistance(moved, p).value / static_cast<double>(p.cols());
    sparse += laplacianDistance(moved, p, g.mask).value / static_cast<double>(p.cols());
  }
  EXPECT_NEAR(complete, 0.0042, 0.0004);
  EXPECT_GT(sparse, 7.0 * complete);
  EXPECT_LT(sparse, 13.0 * complete);
}

TEST(FormationGraphTest, IsConnectedAndKeepsEveryAgentsNearestNeighbourForEveryShape) {
  for (const FormationShape s : kShapes) {
    const Eigen::Matrix3Xd p = shape(s);
    for (const double fraction : {0.01, 0.3, 0.6}) {
      const FormationGraph g = sparseFormationGraph(p, fraction);
      ASSERT_EQ(g.status, FormationGraphStatus::kOk) << toString(s);
      EXPECT_TRUE(connected(g.mask)) << toString(s) << " " << fraction;
      EXPECT_GE(g.edges, g.target_edges);
      EXPECT_GE(g.edges, static_cast<int>(p.cols()) - 1);
      for (Eigen::Index a = 0; a < p.cols(); ++a) {
        double nearest = std::numeric_limits<double>::infinity();
        for (Eigen::Index b = 0; b < p.cols(); ++b) {
          if (b != a) nearest = std::min(nearest, (p.col(a) - p.col(b)).norm());
        }
        bool kept = false;
        for (Eigen::Index b = 0; b < p.cols(); ++b) {
          kept = kept || (g.mask(a, b) != 0.0 && (p.col(a) - p.col(b)).norm() <= nearest + 1e-12);
        }
        EXPECT_TRUE(kept) << toString(s) << " agent " << a;
      }
    }
  }
}

TEST(FormationGraphTest, JoinsTheFourCornersOfTheRectangle) {
  // The contour of the elongated rectangle: its corners are the hull's vertices, and each is
  // joined to the nearest other corners (the short edge and a long edge).
  const Eigen::Matrix3Xd p = shape(FormationShape::kRectangle);
  const FormationGraph g = sparseFormationGraph(p, 0.05);
  ASSERT_EQ(g.status, FormationGraphStatus::kOk);
  EXPECT_EQ(g.contour_agents, 4);
  std::vector<Eigen::Index> corners;
  for (Eigen::Index a = 0; a < p.cols(); ++a) {
    if (std::abs(std::abs(p(0, a)) - p.row(0).cwiseAbs().maxCoeff()) < 1e-9) corners.push_back(a);
  }
  ASSERT_EQ(corners.size(), 4u);
  int corner_edges = 0;
  for (const Eigen::Index a : corners) {
    for (const Eigen::Index b : corners) corner_edges += a < b && g.mask(a, b) != 0.0;
  }
  EXPECT_GE(corner_edges, 4);  // a closed ring round the outline
}

TEST(FormationGraphTest, TheWholeFractionIsTheCompleteGraph) {
  const FormationGraph g = sparseFormationGraph(shape(FormationShape::kCone), 1.0);
  ASSERT_EQ(g.status, FormationGraphStatus::kOk);
  EXPECT_EQ(g.edges, 190);
}

TEST(FormationGraphTest, IsDeterministic) {
  const Eigen::Matrix3Xd p = shape(FormationShape::kRandom, 40);
  const FormationGraph a = sparseFormationGraph(p, 0.3);
  const FormationGraph b = sparseFormationGraph(p, 0.3);
  EXPECT_EQ(a.mask, b.mask);
}

TEST(FormationGraphTest, ReportsBadInput) {
  EXPECT_EQ(sparseFormationGraph(Eigen::Matrix3Xd(3, 1), 0.3).status,
            FormationGraphStatus::kTooFewAgents);
  Eigen::Matrix3Xd bad = shape(FormationShape::kCube, 6);
  EXPECT_EQ(sparseFormationGraph(bad, 0.0).status, FormationGraphStatus::kBadFraction);
  EXPECT_EQ(sparseFormationGraph(bad, 1.5).status, FormationGraphStatus::kBadFraction);
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sparseFormationGraph(bad, 0.3).status, FormationGraphStatus::kNonFinite);
  EXPECT_EQ(sparseFormationGraph(bad, 0.3).mask.size(), 0);
}

}  // namespace
}  // namespace flip::planning
