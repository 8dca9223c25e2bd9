// The fixed sparse graph of the laplacian_sparse baseline: a deterministic subset of the desired
// formation's complete graph that keeps its outer contour and each agent's nearest neighbour, is
// rigid (pins the shape: the Laplacian distance over it has no flat direction but the similarity
// ones), and is filled up with the shortest remaining edges (rule: docs/planner.md, "Baselines").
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
  // Edges the rule requires (contour, nearest neighbour, rigidity): when they alone exceed the
  // fraction, they are all kept and `edges` is above the target (3D: at least 3 N - 6).
  int required_edges = 0;
  int target_edges = 0;  // ceil(edge_fraction * N (N - 1) / 2), at least N - 1
  // The mask's rigidity matrix has the complete graph's rank (always, unless the numerics fail).
  bool rigid = false;
};

// The graph of `desired` (3 x N, metres). Deterministic: the same points give the same mask (ties
// broken by the lower agent index). O(N^4) in the worst case (the rigidity test projects each
// candidate edge on up to 3 N rows): a few milliseconds for N = 20 and about 0.1 s for N = 100 on
// the development machine, once per desired formation; not meant for thousands.
FormationGraph sparseFormationGraph(const Eigen::Matrix3Xd& desired, double edge_fraction);

}  // namespace flip::planning
