// The formation term of the Laplacian baselines (Quan et al., ICRA 2022; docs/planner.md,
// "Baselines"): at each formation stamp t_m, J_f = w sum_m f(P_m), with f the normalized-Laplacian
// distance (metrics.hpp) between P_m (own position from the trajectory being optimized, the others
// predicted) and the desired formation restricted to the slots present, over the complete graph or
// a fixed edge mask, optionally after rejecting inconsistent neighbours (consistency_clique.hpp).
#pragma once

#include "flip/planning/consistency_clique.hpp"
#include "flip/planning/metrics.hpp"
#include "flip/planning/ofps.hpp"
#include "flip/planning/penalties.hpp"

#include <Eigen/Core>

#include <vector>

namespace flip::planning {

// One cycle's inputs (not owned; read during prepare() only).
struct LaplacianStampsSetup {
  const Eigen::Matrix3Xd* desired = nullptr;      // one column per slot, metres
  int self_slot = -1;                             // own column of desired
  const PredictedNeighbors* predicted = nullptr;  // the others at each stamp (predictNeighbors)
  const EdgeMask* mask = nullptr;                 // over all slots; null: the complete graph
  // Non-null: at each stamp the neighbours outside the maximum consistent set are left out.
  const ConsistencyParams* consistency = nullptr;
};

struct LaplacianStampsSummary {
  int stamps = 0;              // stamps with a term: 3 agents or more in the graph, the own one too
  double mean_agents = 0.0;    // mean graph size over those stamps, the own agent included
  double mean_rejected = 0.0;  // mean neighbours left out by the consistency test, over all stamps
};

class LaplacianFormation {
 public:
  // Builds every stamp's graph (desired Laplacian, the others' columns). Allocates; once per cycle.
  LaplacianStampsSummary prepare(const LaplacianStampsSetup& setup);
  void clear() { stamps_.clear(); }
  bool empty() const { return stamps_.empty(); }

  // weight * sum_m f(P_m) at the prepared stamps; ADDS its gradient w.r.t. (C, T) at fixed C
  // (df/dp_own from LaplacianDistance::evaluateAgent, chained through locateStamp /
  // addStampGradient). Stamps past the end take the end position. Allocates nothing.
  double penalty(const TrajectoryView& traj, double weight, GradientSink grad);

 private:
  struct Graph {
    std::vector<int> slots;  // ascending
    LaplacianDistance distance;
  };
  struct Stamp {
    double time = 0.0;
    int graph = 0;        // index into graphs_
    int self_column = 0;  // own column of positions (written at each evaluation)
    Eigen::Matrix3Xd positions;
  };
  // The graph over `slots`, built on first use; -1 if its desired Laplacian is undefined.
  int graphFor(const LaplacianStampsSetup& setup, const std::vector<int>& slots);

  std::vector<Graph> graphs_;
  std::vector<Stamp> stamps_;
};

}  // namespace flip::planning
