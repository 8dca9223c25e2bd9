// The whole FLIP method in one process: 20 agents in a cube through a seeded forest, planning in
// turn with perfect tracking (tools/harness). What a user would check: everyone arrives, nothing
// collides, the formation holds, and abnormal agents do not drag the normal ones.
#include "flip/harness/harness.hpp"

#include <gtest/gtest.h>

namespace flip::harness {
namespace {

// Bounds, from measured runs (docs/planner.md): nominal flights give e_dist means of 0.03-0.08 m
// over seeds 1-3; with a frozen and a drifting agent the normal agents' mean is 0.07-0.39 m. The
// paper reports 0.37 for 20 agents and "below 0.5" for the normal agents with 12 % outliers.
constexpr double kNominalEdistBound = 0.25;
constexpr double kFaultEdistBound = 0.5;

TEST(HarnessTest, TwentyAgentsInACubeCrossTheForestInFormation) {
  HarnessConfig cfg;
  cfg.forest.seed = 1;
  const HarnessReport r = runHarness(cfg);
  SCOPED_TRACE(r.toJson());
  ASSERT_EQ(r.agents, 20);
  ASSERT_GE(r.obstacles, 25);  // a real forest, not an empty map
  EXPECT_EQ(r.reached_goal, 20);
  EXPECT_EQ(r.obstacle_collision_samples, 0);
  EXPECT_EQ(r.agent_collision_samples, 0);
  EXPECT_GT(r.min_obstacle_clearance_m, 0.0);
  EXPECT_LT(r.e_dist_normal_mean, kNominalEdistBound);
  EXPECT_LT(r.sim_time_s, 60.0);  // 32 m at up to 1.5 m/s, with detours
}

TEST(HarnessTest, NormalAgentsKeepFormationAroundAFrozenAndADriftingAgent) {
  HarnessConfig cfg;
  cfg.forest.seed = 2;
  protocol::Fault drift{protocol::FaultKind::kDrift};
  drift.drift_velocity_mps = Eigen::Vector3d(0.0, 0.6, 0.0);
  cfg.faults = {Fault{3, 4.0, protocol::Fault{protocol::FaultKind::kHover}}, Fault{10, 4.0, drift}};
  const HarnessReport r = runHarness(cfg);
  SCOPED_TRACE(r.toJson());
  EXPECT_EQ(r.normal_agents, 18);
  EXPECT_EQ(r.reached_goal, 18);
  EXPECT_EQ(r.obstacle_collision_samples, 0);
  EXPECT_EQ(r.agent_collision_samples, 0);  // two abnormal agents may hit each other: nobody steers
  EXPECT_LT(r.e_dist_normal_mean, kFaultEdistBound);
  // The abnormal agents are far out of formation, so the error over everyone is much larger: the
  // normal agents' formation is not the whole swarm's.
  EXPECT_GT(r.e_dist_mean, 3.0 * r.e_dist_normal_mean);
}

}  // namespace
}  // namespace flip::harness
