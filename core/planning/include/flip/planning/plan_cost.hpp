// The cost one planning cycle minimises (FLIP paper Eq. 11): w_effort x jerk energy + w_time x
// total time + the formation penalty (FLIP's OFPS targets, or a Laplacian baseline's term) + the
// integral obstacle, swarm and feasibility penalties,
// as a function of x = [inner waypoints q (3 (M - 1)), time variables tau (M)] through the time
// map T = timeFromTau(tau) and MINCO (s = 3). Exact gradient (finite-difference tested as a
// whole); workspaces sized by reset() and reused by every evaluation.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "flip/planning/distance_field.hpp"
#include "flip/planning/laplacian_formation.hpp"
#include "flip/planning/minco.hpp"
#include "flip/planning/penalties.hpp"
#include "flip/planning/swarm_predictor.hpp"
#include "flip/planning/trajectory.hpp"

namespace flip::planning {

// The fixed data of one optimization (pointers not owned; they outlive the evaluations).
struct PlanCostSetup {
  double t0 = 0.0;                                 // absolute start time of the trajectory
  Eigen::Matrix3d head = Eigen::Matrix3d::Zero();  // start p, v, a
  Eigen::Matrix3d tail = Eigen::Matrix3d::Zero();  // end p, v, a
  int pieces = 2;                                  // M
  std::vector<FormationTarget> targets;            // formation targets (OFPS), may be empty
  double w_formation = 0.0;
  double formation_huber_m = 1.0;
  // The Laplacian baselines' formation term (prepared for this cycle), weighted by w_laplacian;
  // null: none. Used instead of the targets, never with them.
  LaplacianFormation* laplacian = nullptr;
  double w_laplacian = 0.0;
  double w_effort = 80.0;
  double w_time = 80.0;
  IntegralPenaltyParams integral;
  const DistanceField* field = nullptr;   // null: no obstacle term
  const SwarmPredictor* swarm = nullptr;  // null: no swarm term
};

class PlanCost {
 public:
  // Takes the setup and sizes the workspaces for its piece count.
  void reset(const PlanCostSetup& setup);
  // The setup in force; weights may be raised between optimizations (pieces may not change).
  PlanCostSetup& setup() { return setup_; }

  // Cost at x (size 4 M - 3) and its gradient into `grad` (resized).
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& grad);

  // The trajectory of the last evaluated x, starting at setup().t0.
  Trajectory trajectory() const { return minco_.trajectory(setup_.t0); }
  const IntegralPenaltyBreakdown& lastPenalties() const { return last_penalties_; }
  // The formation term of the last evaluation (targets and Laplacian term together).
  double lastFormation() const { return last_formation_; }

  // x for inner waypoints q (3 x (M - 1)) and durations T (M).
  static Eigen::VectorXd variables(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T);

 private:
  PlanCostSetup setup_;
  MincoS3 minco_;
  Coefficients grad_c_;
  Eigen::VectorXd grad_t_, grad_t_total_, durations_;
  Eigen::Matrix3Xd waypoints_, grad_q_;
  IntegralPenaltyBreakdown last_penalties_;
  double last_formation_ = 0.0;
};

}  // namespace flip::planning
