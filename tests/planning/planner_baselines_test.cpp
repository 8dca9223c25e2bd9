// The Planner with a Laplacian baseline's formation term: the term pulls towards the formation, it
// replaces the OFPS targets, the clique variant leaves an outlier out, and safety still wins.
#include "flip/planning/planner.hpp"
#include "flip/planning/planner_params.hpp"

#include <gtest/gtest.h>

#include <string>

namespace flip::planning {
namespace {

Trajectory hoverAt(const Eigen::Vector3d& p, double duration = 20.0) {
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  return Trajectory(0.0, Eigen::VectorXd::Constant(1, duration), c);
}

// Six neighbours hover in their places of a 7-agent formation (a 2 m grid); our place is the
// seventh, below the grid's centre, and our goal is elsewhere: only the formation pulls us there.
struct Scene {
  Eigen::Matrix3Xd desired{3, 7};
  std::vector<Trajectory> hover;
  const Eigen::Vector3d offset{10.0, 0.0, 1.5};
  const int self = 6;
  PlannerInput in;

  Scene() {
    desired << 0, 2, 4, 0, 2, 4, 2, 0, 0, 0, 2, 2, 2, 1, 0, 0, 0, 0, 0, 0, -1.0;
    hover.reserve(6);
    for (int k = 0; k < 6; ++k) {
      hover.push_back(hoverAt(desired.col(k) + offset));
      in.neighbors.push_back({k, &hover.back()});
    }
    in.start_state.setZero();
    in.start_state.col(0) = desired.col(self) + offset + Eigen::Vector3d(0.0, 0.0, 1.0);
    in.start_state(0, 1) = 0.5;
    in.goal = in.start_state.col(0) + Eigen::Vector3d(2.0, 0.0, 0.0);
    in.desired_formation = &desired;
    in.self_slot = self;
  }
  Eigen::Vector3d place() const { return desired.col(self) + offset; }
};

PlannerParams paramsFor(FormationMethod method) {
  PlannerParams p;
  p.formation_method = method;
  return p;
}

double meanDistance(const Trajectory& traj, const Eigen::Vector3d& place) {
  double sum = 0.0;
  for (int m = 0; m <= 20; ++m) sum += (traj.positionAt(0.2 * m) - place).norm();
  return sum / 21.0;
}

const FormationMethod kBaselines[] = {FormationMethod::kLaplacian,
                                      FormationMethod::kLaplacianSparse,
                                      FormationMethod::kLaplacianClique};

TEST(PlannerBaselinesTest, EachBaselinePullsTheAgentTowardsItsPlace) {
  Scene scene;
  PlannerParams off;
  off.formation_enabled = false;
  const PlanResult free = Planner(off).plan(scene.in);
  ASSERT_TRUE(isUsable(free.status)) << toString(free.status);
  for (const FormationMethod method : kBaselines) {
    Planner planner(paramsFor(method));
    const PlanResult r = planner.plan(scene.in);
    ASSERT_EQ(r.status, PlanStatus::kOk) << toString(method) << ": " << toString(r.status);
    EXPECT_EQ(r.diagnostics.laplacian_stamps, 21) << toString(method);
    EXPECT_DOUBLE_EQ(r.diagnostics.laplacian_mean_agents, 7.0) << toString(method);
    EXPECT_GT(r.diagnostics.formation_cost, 0.0) << toString(method);
    // OFPS does not run: its fields stay zero.
    EXPECT_EQ(r.diagnostics.ofps_valid_stamps, 0);
    EXPECT_EQ(r.diagnostics.ofps_mean_inliers, 0.0);
    EXPECT_TRUE(r.ofps.stamps.empty());
    EXPECT_LT(meanDistance(r.trajectory, scene.place()),
              0.8 * meanDistance(free.trajectory, scene.place()))
        << toString(method);
  }
}

TEST(PlannerBaselinesTest, OnlyTheCliqueVariantLeavesADisplacedNeighbourOut) {
  Scene scene;
  scene.hover[2] = hoverAt(scene.desired.col(2) + scene.offset + Eigen::Vector3d(0.0, 3.0, 0.0));
  const PlanResult plain = Planner(paramsFor(FormationMethod::kLaplacian)).plan(scene.in);
  const PlanResult clique = Planner(paramsFor(FormationMethod::kLaplacianClique)).plan(scene.in);
  ASSERT_TRUE(isUsable(plain.status)) << toString(plain.status);
  ASSERT_TRUE(isUsable(clique.status)) << toString(clique.status);
  EXPECT_DOUBLE_EQ(plain.diagnostics.laplacian_mean_agents, 7.0);
  EXPECT_DOUBLE_EQ(plain.diagnostics.laplacian_mean_rejected, 0.0);
  EXPECT_DOUBLE_EQ(clique.diagnostics.laplacian_mean_agents, 6.0);
  EXPECT_DOUBLE_EQ(clique.diagnostics.laplacian_mean_rejected, 1.0);
  // Without the outlier the rest of the grid says where our place is.
  EXPECT_LT(meanDistance(clique.trajectory, scene.place()),
            meanDistance(plain.trajectory, scene.place()));
}

TEST(PlannerBaselinesTest, SafetyIsNeverTradedForTheLaplacianFormation) {
  // Our place is taken by a hovering agent outside the formation (no slot of it: avoided, not
  // part of the graph), and a huge weight pulls us there: the plan with the formation fails its
  // check, the one without it passes.
  Scene scene;
  const Trajectory squatter = hoverAt(scene.place());
  scene.in.neighbors.push_back({99, &squatter});
  PlannerParams params = paramsFor(FormationMethod::kLaplacian);
  params.laplacian.weight = 1e8;
  scene.in.start_state.col(0) = scene.place() + Eigen::Vector3d(1.2, 0.0, 0.0);
  scene.in.goal = scene.in.start_state.col(0) + Eigen::Vector3d(0.0, 3.0, 0.0);
  const PlanResult r = Planner(params).plan(scene.in);
  ASSERT_EQ(r.status, PlanStatus::kWithoutFormation) << toString(r.status);
  EXPECT_EQ(r.diagnostics.first_failure, PlanStatus::kAgentCollision);
  EXPECT_GE(r.diagnostics.min_agent_distance, 2.0 * params.agent_radius);
  EXPECT_EQ(r.diagnostics.laplacian_stamps, 21);
}

TEST(PlannerBaselinesTest, TheBaselineSettingsAreNamedAndChecked) {
  PlannerParams p;
  ASSERT_TRUE(setPlannerParam(p, "laplacian_weight", 250.0).ok());
  ASSERT_TRUE(setPlannerParam(p, "laplacian_edge_fraction", 0.5).ok());
  ASSERT_TRUE(setPlannerParam(p, "laplacian_clique_tolerance_m", 0.4).ok());
  EXPECT_EQ(p.laplacian.weight, 250.0);
  EXPECT_EQ(p.laplacian.edge_fraction, 0.5);
  EXPECT_EQ(p.laplacian.consistency.tolerance_m, 0.4);
  EXPECT_TRUE(validateParams(p).ok());
  p.laplacian.edge_fraction = 1.5;
  const Status s = validateParams(p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("planner.laplacian_edge_fraction: must be in (0, 1], got 1.5"),
            std::string::npos)
      << s.error().message;
  EXPECT_STREQ(toString(FormationMethod::kLaplacianSparse), "laplacian_sparse");
}

}  // namespace
}  // namespace flip::planning
