// The shared expiry and extrapolation rule for other agents' broadcast trajectories.
#include "flip/planning/prediction.hpp"

#include <algorithm>
#include <cmath>

namespace flip::planning {

namespace {
bool unusable(const Trajectory& trajectory, double t_abs) {
  return trajectory.empty() || !std::isfinite(t_abs);
}
}  // namespace

bool isFresh(const Trajectory& trajectory, double now, const PredictionRule& rule) {
  return !trajectory.empty() && std::isfinite(now) &&
         now - trajectory.startTime() <= rule.max_age_s;
}

std::optional<Eigen::Vector3d> predictPosition(const Trajectory& trajectory, double t_abs,
                                               const PredictionRule& rule) {
  if (unusable(trajectory, t_abs)) return std::nullopt;
  const double t_rel = t_abs - trajectory.startTime();
  if (t_rel <= trajectory.duration()) return trajectory.position(t_rel);
  const double beyond = std::min(t_rel - trajectory.duration(), rule.max_extrapolation_s);
  const double end = trajectory.duration();
  return trajectory.position(end) + beyond * trajectory.velocity(end);
}

Eigen::Vector3d predictVelocity(const Trajectory& trajectory, double t_abs,
                                const PredictionRule& rule) {
  if (unusable(trajectory, t_abs)) return Eigen::Vector3d::Zero();
  const double t_rel = t_abs - trajectory.startTime();
  if (t_rel <= trajectory.duration()) return trajectory.velocity(t_rel);
  if (t_rel - trajectory.duration() < rule.max_extrapolation_s) {
    return trajectory.velocity(trajectory.duration());
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace flip::planning
