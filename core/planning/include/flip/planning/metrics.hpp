// Formation metrics: the Sim(3)-aligned formation error e_dist (FLIP paper Eq. 1) and the
// normalized-Laplacian formation distance of Quan et al. with its gradient, over the complete graph
// or an edge mask. Definitions: docs/metrics.md.
#pragma once

#include "flip/planning/sim3.hpp"

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace flip::planning {

enum class FormationErrorStatus {
  kOk,            // value and alignment valid
  kDegenerate,    // value valid, alignment not unique: the selected actual or desired points are
                  // coincident or collinear (a collapsed swarm lands here, with a large value)
  kTooFewAgents,  // fewer than 3 selected agents: any 1 or 2 points fit exactly; value is NaN
  kSizeMismatch,  // actual and desired (or the mask) have different agent counts; value is NaN
  kBadSelection,  // an index is out of range or repeated; value is NaN
  kNonFinite,     // NaN or infinity in a selected column; value is NaN
};
const char* toString(FormationErrorStatus status);
// True when FormationError::value holds a number (kOk, kDegenerate).
bool hasValue(FormationErrorStatus status);

struct FormationError {
  FormationErrorStatus status = FormationErrorStatus::kTooFewAgents;
  // e_dist = (1/n) sum_i || p_i^des - (s R p_i + t) || over the n selected agents, with (s, R, t)
  // the least-squares Sim(3) from actual to desired: metres in desired-formation units.
  double value = std::numeric_limits<double>::quiet_NaN();
  double max_residual = std::numeric_limits<double>::quiet_NaN();  // largest single residual
  Sim3 alignment;                                                  // actual -> desired
  int agents = 0;                                                  // n, the agents that were used
};

// e_dist over all agents. actual and desired: 3 x N, column i is agent (slot) i.
FormationError formationError(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired);
// e_dist over the listed agents only (e.g. the normal agents): the Sim(3) is fitted on them and the
// mean is taken over them. Other columns are not read, so they may hold NaN.
FormationError formationErrorSubset(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                                    const std::vector<int>& agents);
// Same with a mask: include[i] selects agent i; include.size() must be N.
FormationError formationErrorMasked(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                                    const std::vector<bool>& include);

// Time average e_bar = mean of e_dist over the evaluation instants that have a value; instants
// without one (too few agents, bad data) are counted as skipped, not as zero.
class FormationErrorAverage {
 public:
  void add(const FormationError& instant);
  double mean() const;  // NaN before the first instant with a value
  int samples() const { return samples_; }
  int skipped() const { return skipped_; }

 private:
  double sum_ = 0.0;
  int samples_ = 0;
  int skipped_ = 0;
};

enum class LaplacianStatus {
  kOk,            // value (and gradient when asked) valid
  kTooFewAgents,  // fewer than 2 agents
  kSizeMismatch,  // positions and the desired formation have different agent counts
  kNonFinite,     // NaN or infinity in the input
  kDegenerate,    // an agent's degree D_i is ~0 (all agents coincide, or an agent has no edge of
                  // the mask): L is undefined
  kBadAgent,      // the agent index is out of range
  kNoDesired,     // evaluate called before a successful setDesired
  kBadMask,       // the edge mask is not N x N, not symmetric 0/1, or has a diagonal entry
};
const char* toString(LaplacianStatus status);

struct LaplacianResult {
  LaplacianStatus status = LaplacianStatus::kNoDesired;
  double value = std::numeric_limits<double>::quiet_NaN();  // f, dimensionless
};

// Which edges a sparse Laplacian keeps: N x N, symmetric, 1 on an edge and 0 elsewhere (diagonal
// 0). Stored as doubles so it multiplies the weight matrix directly.
using EdgeMask = Eigen::MatrixXd;

// Normalized-Laplacian formation distance (Quan et al., ICRA 2022; docs/metrics.md):
// A_ij = ||p_i - p_j||^2, D_i = sum_j A_ij, L = I - D^-1/2 A D^-1/2, f = ||L(p) - L(p_des)||_F^2.
// With an edge mask, A_ij = 0 off the mask and the degrees sum over the mask's edges only.
// Invariant to translation, rotation and uniform scale. The gradients are the exact derivatives of
// f (not Quan's normalized direction). Buffers are sized in setDesired and reused: evaluations
// with the same N allocate nothing.
class LaplacianDistance {
 public:
  // Stores L(desired) of the complete graph; desired is 3 x N.
  LaplacianStatus setDesired(const Eigen::Matrix3Xd& desired);
  // The same over the edges of `mask` (N x N, see EdgeMask); every agent needs one edge at least.
  LaplacianStatus setDesired(const Eigen::Matrix3Xd& desired, const EdgeMask& mask);
  int agents() const { return static_cast<int>(desired_laplacian_.rows()); }
  bool masked() const { return mask_.size() > 0; }

  // f at positions (3 x N) and, when grad is given, df/dp for every agent (resized to 3 x N).
  LaplacianResult evaluate(const Eigen::Matrix3Xd& positions, Eigen::Matrix3Xd* grad = nullptr);
  // f and df/dp_agent only, what one agent's planner needs. O(N^2).
  LaplacianResult evaluateAgent(const Eigen::Matrix3Xd& positions, int agent,
                                Eigen::Vector3d* grad);

 private:
  LaplacianStatus store(const Eigen::Matrix3Xd& desired);
  LaplacianStatus prepare(const Eigen::Matrix3Xd& positions);
  void computeEdgeTerms();
  double edgeGrad(int i, int k) const;
  double edgeFactor(int i, int k) const { return mask_.size() > 0 ? mask_(i, k) : 1.0; }

  EdgeMask mask_;  // empty: the complete graph
  Eigen::MatrixXd desired_laplacian_;
  Eigen::MatrixXd weights_;          // A
  Eigen::MatrixXd delta_;            // L(p) - L(p_des)
  Eigen::VectorXd inv_sqrt_degree_;  // D^-1/2
  Eigen::VectorXd r_;                // r_i = 2 D_i^-3/2 sum_m A_im dL_im D_m^-1/2
};

// Fills laplacian (N x N) with L = I - D^-1/2 A D^-1/2 of the points; kDegenerate if a degree ~0.
LaplacianStatus normalizedLaplacian(const Eigen::Matrix3Xd& points, Eigen::MatrixXd& laplacian);

// One-shot f(positions, desired) with the optional all-agent gradient.
LaplacianResult laplacianDistance(const Eigen::Matrix3Xd& positions,
                                  const Eigen::Matrix3Xd& desired,
                                  Eigen::Matrix3Xd* grad = nullptr);
// The same over the edges of `mask`.
LaplacianResult laplacianDistance(const Eigen::Matrix3Xd& positions,
                                  const Eigen::Matrix3Xd& desired, const EdgeMask& mask,
                                  Eigen::Matrix3Xd* grad = nullptr);

}  // namespace flip::planning
