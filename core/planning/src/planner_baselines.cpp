// The Planner's formation step for the Laplacian baselines: the others predicted at the formation
// stamps exactly as OFPS predicts them, the stamp graphs, and the term handed to the cost.
#include "flip/planning/formation_graph.hpp"
#include "flip/planning/planner.hpp"

namespace flip::planning {

const char* toString(FormationMethod method) {
  switch (method) {
    case FormationMethod::kOfps:
      return "flip";
    case FormationMethod::kLaplacian:
      return "laplacian";
    case FormationMethod::kLaplacianSparse:
      return "laplacian_sparse";
    case FormationMethod::kLaplacianClique:
      return "laplacian_clique";
  }
  return "unknown";
}

std::optional<FormationMethod> formationMethodFromString(std::string_view name) {
  for (const FormationMethod m :
       {FormationMethod::kOfps, FormationMethod::kLaplacian, FormationMethod::kLaplacianSparse,
        FormationMethod::kLaplacianClique}) {
    if (name == toString(m)) return m;
  }
  return std::nullopt;
}

const EdgeMask* Planner::sparseMask(const Eigen::Matrix3Xd& desired) {
  const bool same =
      sparse_mask_.size() > 0 && sparse_mask_fraction_ == params_.laplacian.edge_fraction &&
      sparse_mask_formation_.cols() == desired.cols() && sparse_mask_formation_ == desired;
  if (!same) {
    FormationGraph graph = sparseFormationGraph(desired, params_.laplacian.edge_fraction);
    if (graph.status != FormationGraphStatus::kOk) return nullptr;
    sparse_mask_ = std::move(graph.mask);
    sparse_mask_formation_ = desired;
    sparse_mask_fraction_ = params_.laplacian.edge_fraction;
  }
  return &sparse_mask_;
}

void Planner::prepareLaplacian(const PlannerInput& in, const std::vector<double>& stamps,
                               PlanCostSetup& cost, PlanDiagnostics& diag) {
  const Eigen::Matrix3Xd& desired = *in.desired_formation;
  // The same screening (stale neighbours out at the planning time) and prediction as computeOfps.
  const NeighborFilter filter{static_cast<int>(desired.cols()), in.self_slot,
                              params_.ofps.validate_trajectories, stamps.front(),
                              &params_.prediction};
  predictNeighbors(in.neighbors, stamps, filter, laplacian_prediction_);
  LaplacianStampsSetup setup;
  setup.desired = &desired;
  setup.self_slot = in.self_slot;
  setup.predicted = &laplacian_prediction_;
  const FormationMethod method = params_.formation_method;
  if (method == FormationMethod::kLaplacianSparse) {
    setup.mask = sparseMask(desired);
    if (setup.mask == nullptr) return;  // no graph: no formation term this cycle
  }
  if (method == FormationMethod::kLaplacianClique)
    setup.consistency = &params_.laplacian.consistency;
  const LaplacianStampsSummary summary = laplacian_.prepare(setup);
  diag.laplacian_stamps = summary.stamps;
  diag.laplacian_mean_agents = summary.mean_agents;
  diag.laplacian_mean_rejected = summary.mean_rejected;
  cost.laplacian = &laplacian_;
  cost.w_laplacian = params_.laplacian.weight;
}

}  // namespace flip::planning
