// A quintic stop with zero end velocity and acceleration, and the hold after it.
#include "flip/planning/stopping.hpp"

#include <algorithm>
#include <cmath>

namespace flip::planning {

Trajectory stoppingTrajectory(const Eigen::Matrix3d& state, double t0, const StopLimits& limits,
                              double hold_s, const Eigen::Vector3d& end_offset) {
  const Eigen::Vector3d p0 = state.col(0);
  const Eigen::Vector3d v0 = state.col(1);
  const Eigen::Vector3d a0 = state.col(2);
  const double v = v0.norm();
  const double a = a0.norm();
  // A quintic stop from speed v over T peaks at about 6 v / T^2 of jerk and 1.5 v / T of
  // deceleration; the initial acceleration must be undone within T as well.
  double T = std::max(
      {limits.min_duration_s, std::sqrt(6.0 * v / limits.max_jerk), 1.5 * v / limits.max_acc});
  T = std::max(T, a * T / limits.max_acc);
  // An offset end point moves like a rest-to-rest hop: 5.8 d / T^2 of peak acceleration.
  T = std::max(T, std::sqrt(5.8 * end_offset.norm() / limits.max_acc));
  const Eigen::Vector3d p1 = p0 + 0.5 * T * v0 + T * T / 12.0 * a0 + end_offset;
  // Boundary conditions p(0) = p0, p'(0) = v0, p''(0) = a0, p(T) = p1, p'(T) = p''(T) = 0.
  const Eigen::Vector3d dp = p1 - p0 - v0 * T - 0.5 * a0 * T * T;
  const Eigen::Vector3d dv = -v0 - a0 * T;
  const Eigen::Vector3d da = -a0;
  Coefficients c = Coefficients::Zero(12, 3);
  c.row(0) = p0.transpose();
  c.row(1) = v0.transpose();
  c.row(2) = 0.5 * a0.transpose();
  c.row(3) = ((10.0 * dp - 4.0 * T * dv + 0.5 * T * T * da) / std::pow(T, 3)).transpose();
  c.row(4) = ((-15.0 * dp + 7.0 * T * dv - T * T * da) / std::pow(T, 4)).transpose();
  c.row(5) = ((6.0 * dp - 3.0 * T * dv + 0.5 * T * T * da) / std::pow(T, 5)).transpose();
  c.row(6) = p1.transpose();
  Eigen::VectorXd durations(2);
  durations << T, std::max(hold_s, 1e-3);
  return Trajectory(t0, durations, c);
}

}  // namespace flip::planning
