// An in-process check of the whole FLIP method (a test tool, not the product): N agents plan in
// turn on a synthetic clock with perfect tracking, through a seeded OctoMap forest, with FCL
// collision checks and the Sim(3)-aligned formation error. The product runs one process per agent.
#pragma once

#include "flip/planning/formations.hpp"
#include "flip/planning/planner.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/world/forest.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace flip::harness {

// An abnormal agent from `at_s` on: it acts `fault` out as a flip_agent would (agent::FaultState)
// and republishes its motion every period, so it never goes stale for the others.
struct Fault {
  int agent = 0;
  double at_s = 0.0;  // sim time the fault starts
  protocol::Fault fault{protocol::FaultKind::kHover};
};

struct HarnessConfig {
  planning::FormationSpec formation;  // default: 20-agent cube, 1.5 m spacing
  Eigen::Vector3d start_centre = Eigen::Vector3d(-16.0, 0.0, 2.5);  // formation centroid at start
  Eigen::Vector3d goal_centre = Eigen::Vector3d(16.0, 0.0, 2.5);    // formation centroid at goal
  world::ForestParams forest = defaultForest();
  double esdf_resolution_m = 0.2;
  double ceiling_m = 6.0;  // planner ceiling (ESDF obstacle above)
  planning::PlannerParams planner;
  double replan_period_s = 1.0;  // sim seconds between an agent's replans
  double check_dt_s = 0.05;      // collision / e_dist sampling step
  double max_sim_time_s = 90.0;
  double collision_radius_m = 0.15;  // agent sphere for the FCL checks
  double goal_tolerance_m = 0.5;     // reached = within this of the own goal
  std::vector<Fault> faults;

  static world::ForestParams defaultForest();
};

struct HarnessReport {
  int agents = 0;
  int normal_agents = 0;
  int reached_goal = 0;                // normal agents within goal_tolerance at the end
  int obstacle_collision_samples = 0;  // (agent, sample) pairs in collision with the map
  int agent_collision_samples = 0;     // (pair, sample) overlaps with at least one normal agent
  int abnormal_pair_collision_samples = 0;  // overlaps between two abnormal agents (nobody steers)
  double min_agent_distance_m = 0.0;        // centre to centre, all agents
  double min_obstacle_clearance_m = 0.0;
  double e_dist_mean = 0.0;         // time average of e_dist over all agents
  double e_dist_normal_mean = 0.0;  // time average over normal agents only
  double e_dist_normal_final = 0.0;
  double e_dist_normal_max = 0.0;
  double plan_ms_mean = 0.0;
  double plan_ms_max = 0.0;
  int plans = 0;
  int plan_failures = 0;    // cycles that kept the previous trajectory
  double sim_time_s = 0.0;  // when every normal agent had reached its goal (or the cap)
  std::string forest_status;
  int obstacles = 0;
  std::vector<double> goal_distance_m;  // per agent, at the end
  std::vector<int> plan_failures_per_agent;
  std::vector<std::string> last_failure;     // per agent: status of its last failed plan
  std::vector<double> e_dist_normal_series;  // e_dist of the normal agents at each replan instant

  std::string toJson() const;
};

HarnessReport runHarness(const HarnessConfig& config);

}  // namespace flip::harness
