// Abnormal-agent rejection of the laplacian_clique baseline (after Zhou et al.'s RE-Formation):
// the largest set of agents whose pairwise predicted distances all match the desired ones under
// one common scale, found as a maximum clique of the pairwise-consistency graph.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace flip::planning {

struct ConsistencyParams {
  // A pair (i, j) is consistent when | d_ij - s d#_ij | <= tolerance_m, with d the predicted and d#
  // the desired distance and s the median of d_ij / d#_ij over all pairs (metres, world units).
  // 0.3 m: two agents each within the RANSAC inlier threshold (0.15 m) of their place. Raise it
  // when obstacles deform the formation and normal agents get rejected.
  double tolerance_m = 0.3;
  // The exact branch-and-bound search runs for at most this many agents (it keeps one 64-bit set
  // per level) and this many branches; beyond either, the greedy answer (or the best clique found
  // so far, never smaller) is returned.
  int exact_max_agents = 64;
  int max_branches = 20000;
};

enum class ConsistencyStatus {
  kExact,     // `members` is a maximum clique
  kGreedy,    // too many agents or branches: a maximal clique by min-degree peeling
  kTooFew,    // fewer than 3 agents: no test, every agent kept
  kBadInput,  // sizes differ, non-finite values, or coincident desired points: every agent kept
};
const char* toString(ConsistencyStatus status);

struct ConsistentSet {
  ConsistencyStatus status = ConsistencyStatus::kTooFew;
  std::vector<int> members;  // ascending column indices of the kept agents
  double scale = 1.0;        // s, the median distance ratio (1 when no test ran)
  int consistent_pairs = 0;  // edges of the consistency graph
  int branches = 0;          // nodes of the exact search
};

// actual: predicted positions (3 x n, world), desired: the same agents' desired positions (3 x n).
// Pure; allocates per call (once per stamp and cycle, not in the optimizer's loop).
ConsistentSet maxConsistentSet(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                               const ConsistencyParams& params);

}  // namespace flip::planning
