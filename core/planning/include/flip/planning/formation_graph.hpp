// The fixed sparse graph of the laplacian_sparse baseline: a deterministic subset of the desired
// formation's complete graph that keeps its outer contour, each agent's nearest neighbour and
// connectivity, filled up with the shortest remaining edges (rule: docs/planner.md, "Baselines").
#pragma once

#include "flip/planning/metrics.hpp"

#include <Eigen/Core>

namespace flip::planning {

enum class FormationGraphStatus {
  kOk,            // mask valid: symmetric, every agent on one edge at least, connected
  kTooFewAgents,  // fewer than 2 agents: no edge exists; mask empty
  kNonFinite,     // NaN or infinity in the desired formation; mask empty
  kBadFraction,   // edge_fraction outside (0, 1]; mask empty
};
const char* toString(FormationGraphStatus status);

struct FormationGraph {
  FormationGraphStatus status = FormationGraphStatus::kTooFewAgents;
  EdgeMask mask;           // N x N, see EdgeMask
  int edges = 0;           // edges in the mask
  int contour_agents = 0;  // agents found on the convex hull (step 1)
  // Edges the rule requires (contour, nearest neighbour, connecting): when they alone exceed the
  // fraction, they are all kept and `edges` is above the target.
  int required_edges = 0;
  int target_edges = 0;  // ceil(edge_fraction * N (N - 1) / 2), at least N - 1
};

// The graph of `desired` (3 x N, metres). Deterministic: the same points give the same mask on
// every platform (ties broken by the lower agent index). O(N^2 log N).
FormationGraph sparseFormationGraph(const Eigen::Matrix3Xd& desired, double edge_fraction);

}  // namespace flip::planning
