// Ground-truth collision checks for the world process: spheres against the OctoMap through FCL's
// fcl::OcTree, and agent-against-agent pairs by a sort-and-sweep over sphere centres.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

namespace flip::world {

enum class CollisionStatus {
  kOk,                // every agent was checked
  kInvalidParams,     // radius not finite or <= 0, or clearance cap <= 0: nothing was checked
  kSkippedNonFinite,  // some positions were NaN or infinite; those agents were left out
};
const char* toString(CollisionStatus status);

// A sphere against the obstacles.
struct SphereClearance {
  bool colliding = false;
  // Distance (m) from the sphere's surface to the nearest occupied leaf. When colliding it is
  // minus FCL's penetration depth: <= 0 and approximate (libccd's EPA; 0 when the centre is
  // inside a leaf). The cap when nothing lies within it (beyond_cap); +infinity when the map has
  // no occupied leaf.
  double clearance_m = std::numeric_limits<double>::infinity();
  bool beyond_cap = false;
  // Closest points (world frame), valid when !colliding, !beyond_cap and the map is not empty.
  Eigen::Vector3d obstacle_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d sphere_point = Eigen::Vector3d::Zero();
};

// Two agents (indices into the position list, first < second) and the distance between their
// sphere surfaces (centre distance minus two radii; negative when they overlap).
struct AgentPair {
  int first = -1;
  int second = -1;
  double distance_m = std::numeric_limits<double>::infinity();
};

struct AgentPairCheck {
  std::vector<AgentPair> colliding;  // surface distance < 0, ordered by (first, second)
  AgentPair closest;  // smallest surface distance; first = -1 with fewer than 2 agents
};

// All overlapping pairs and the closest pair among spheres of one radius. Sort-and-sweep along the
// axis of largest spread: exact, O(N log N + pairs within reach). Non-finite positions are skipped.
AgentPairCheck checkAgentPairs(const std::vector<Eigen::Vector3d>& positions, double radius_m);

struct SwarmCheckParams {
  double agent_radius_m = 0.15;  // collision sphere per agent (m): a 250 mm quadrotor with props
  // true: one FCL distance query per agent (clearance for the record); false: one collide query
  // per agent (collisions only, cheaper).
  bool compute_clearance = true;
  // Clearances above this (m) are reported as this value: the query cost grows with the volume
  // searched. Raise it only if the record needs larger clearances.
  double max_clearance_m = 2.0;
};

struct SwarmCheck {
  CollisionStatus status = CollisionStatus::kOk;
  std::vector<AgentPair> colliding_pairs;  // agent-agent overlaps, ordered by (first, second)
  AgentPair closest_pair;                  // as in AgentPairCheck
  std::vector<int> obstacle_collisions;    // agents whose sphere intersects an occupied leaf
  // Per agent (same order as the positions): SphereClearance::clearance_m (at most
  // max_clearance_m), NaN for skipped agents; +infinity for all when compute_clearance is false.
  std::vector<double> obstacle_clearance_m;
  double min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  int min_clearance_agent = -1;
  int skipped_agents = 0;
};

class CollisionWorld {
 public:
  // tree may be null (no obstacles). The octree is shared, never modified; occupancy follows its
  // own thresholds, free and unknown leaves are not obstacles.
  explicit CollisionWorld(std::shared_ptr<const octomap::OcTree> tree);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // True when the sphere intersects an occupied leaf. False for a non-finite centre or radius.
  bool sphereCollides(const Eigen::Vector3d& center, double radius_m) const;
  // Collision plus clearance (one FCL distance query; a collide query only when intersecting),
  // searching obstacles up to max_clearance_m from the sphere's surface. Non-finite centre or
  // radius, or a cap <= 0: colliding false and NaN clearance.
  SphereClearance sphereClearance(
      const Eigen::Vector3d& center, double radius_m,
      double max_clearance_m = std::numeric_limits<double>::infinity()) const;
  // Everything the world records at one tick: agent pairs, obstacle collisions, clearances.
  SwarmCheck checkSwarm(const std::vector<Eigen::Vector3d>& positions,
                        const SwarmCheckParams& params) const;

  bool hasObstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flip::world
