// The recorder's metrics of one ground-truth sample: e_dist over all agents and over the normal
// ones, the normalized-Laplacian distance, the closest agent pair and the obstacle clearance.
#pragma once

#include "flip/planning/metrics.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/world/collision.hpp"

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <vector>

namespace flip::recorder {

struct SampleMetricsParams {
  // Collision sphere of one agent (m); use the scenario's agents.radius_m.
  double agent_radius_m = 0.15;
  // true: one FCL distance query per flying agent for the clearance (about 5 ms per sample of
  // 120 agents); false skips them (min_obstacle_clearance_m is then NaN).
  bool compute_clearance = true;
  // Clearances above this (m) are reported as this value; raise it only to record larger ones
  // (the query cost grows with the volume searched).
  double max_clearance_m = 2.0;
};

enum class SampleStatus {
  kOk,             // every agent of the formation is in the sample
  kMissingAgents,  // some agents are absent or non-finite: they are left out of every metric
  kNoDesired,      // no desired formation set: nothing was computed
  kEmpty,          // the sample has no usable agent
};
const char* toString(SampleStatus status);

// Metrics of one sample. Distances in metres; NaN where a metric is undefined.
struct SampleMetrics {
  SampleStatus status = SampleStatus::kNoDesired;
  double sim_time = 0.0;                   // s, the sample's sim time
  int agents = 0;                          // agents in the sample with a finite position
  int normal_agents = 0;                   // of those, without the abnormal or down flag
  int abnormal_agents = 0;                 // with the abnormal flag
  int down_agents = 0;                     // with the down flag
  int colliding_agents = 0;                // with the colliding flag (set by the world)
  int unknown_agents = 0;                  // entries with an id outside the formation (ignored)
  planning::FormationError e_dist;         // over every agent in the sample
  planning::FormationError e_dist_normal;  // over the normal agents only
  // Normalized-Laplacian distance over all agents (dimensionless); NaN unless every agent of
  // the formation is present.
  double laplacian = std::numeric_limits<double>::quiet_NaN();
  // Smallest centre-to-centre distance between two flying (not down) agents (m); a collision
  // when below 2 * agent_radius_m. NaN with fewer than two.
  double min_agent_distance_m = std::numeric_limits<double>::quiet_NaN();
  int closest_first = -1;  // agent ids of that pair
  int closest_second = -1;
  // Smallest distance from a flying agent's sphere surface to an obstacle (m, <= 0 in contact,
  // capped at max_clearance_m); NaN without a map or with compute_clearance false; +infinity
  // when the map has no obstacle.
  double min_obstacle_clearance_m = std::numeric_limits<double>::quiet_NaN();
  int min_clearance_agent = -1;  // its agent id
};

// Evaluates samples against the current desired formation and obstacles. Buffers are sized by
// setDesired and reused, so evaluations with the same formation allocate little.
class SampleEvaluator {
 public:
  explicit SampleEvaluator(const SampleMetricsParams& params = {});

  // desired: 3 x N, column i is agent i's slot (any frame: every metric is Sim(3)-invariant).
  // False (and nothing changes) when it has fewer than one column or a non-finite value.
  bool setDesired(const Eigen::Matrix3Xd& desired);
  // The obstacles for the clearance; null means no map yet.
  void setObstacles(std::shared_ptr<const world::CollisionWorld> obstacles);
  bool hasObstacles() const { return obstacles_ != nullptr; }
  int agents() const { return static_cast<int>(desired_.cols()); }

  SampleMetrics evaluate(const protocol::GroundTruth& sample);

 private:
  SampleMetricsParams params_;
  Eigen::Matrix3Xd desired_;
  planning::LaplacianDistance laplacian_;
  bool laplacian_ok_ = false;
  std::shared_ptr<const world::CollisionWorld> obstacles_;
  Eigen::Matrix3Xd positions_;
  std::vector<uint8_t> present_;
  std::vector<uint8_t> flags_;
  std::vector<int> all_;
  std::vector<int> normal_;
  std::vector<int> flying_ids_;
  std::vector<Eigen::Vector3d> flying_;
};

}  // namespace flip::recorder
