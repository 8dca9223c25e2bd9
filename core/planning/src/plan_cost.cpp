// The assembled cost of one planning cycle: MINCO through the time map, energy, time, penalties.
#include "flip/planning/plan_cost.hpp"

namespace flip::planning {

void PlanCost::reset(const PlanCostSetup& setup) {
  setup_ = setup;
  const int m = setup_.pieces;
  minco_.reset(setup_.head, setup_.tail, m);
  grad_c_.setZero(6 * m, 3);
  grad_t_.setZero(m);
  grad_t_total_.setZero(m);
  durations_.setZero(m);
  waypoints_.setZero(3, m - 1);
  grad_q_.setZero(3, m - 1);
}

Eigen::VectorXd PlanCost::variables(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
  const auto m = T.size();
  Eigen::VectorXd x(4 * m - 3);
  for (Eigen::Index i = 0; i < m - 1; ++i) x.segment<3>(3 * i) = q.col(i);
  for (Eigen::Index i = 0; i < m; ++i) x[3 * (m - 1) + i] = tauFromTime(T[i]);
  return x;
}

double PlanCost::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
  const int m = setup_.pieces;
  grad.resize(x.size());
  for (int i = 0; i < m - 1; ++i) waypoints_.col(i) = x.segment<3>(3 * i);
  for (int i = 0; i < m; ++i) durations_[i] = timeFromTau(x[3 * (m - 1) + i]);
  minco_.generate(waypoints_, durations_);

  grad_c_.setZero();
  grad_t_.setZero();
  double total = setup_.w_effort * minco_.energy();
  minco_.addEnergyGrad(setup_.w_effort, grad_c_, grad_t_);

  const TrajectoryView view{minco_.coeffs(), durations_, setup_.t0};
  GradientSink sink{grad_c_, grad_t_};
  last_penalties_ = integralPenalties(view, setup_.integral, setup_.field, setup_.swarm, sink);
  last_formation_ =
      formationPenalty(view, setup_.targets, setup_.w_formation, setup_.formation_huber_m, sink);
  if (setup_.laplacian != nullptr) {
    last_formation_ += setup_.laplacian->penalty(view, setup_.w_laplacian, sink);
  }
  total += last_penalties_.total() + last_formation_;

  minco_.propagateGrad(grad_c_, grad_t_, grad_q_, grad_t_total_);
  total += setup_.w_time * durations_.sum();
  for (int i = 0; i < m - 1; ++i) grad.segment<3>(3 * i) = grad_q_.col(i);
  for (int i = 0; i < m; ++i) {
    const double tau = x[3 * (m - 1) + i];
    grad[3 * (m - 1) + i] = (grad_t_total_[i] + setup_.w_time) * timeGradTau(tau);
  }
  return total;
}

}  // namespace flip::planning
