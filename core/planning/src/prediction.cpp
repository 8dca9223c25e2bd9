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

double staleMargin(const Trajectory& trajectory, double now, const PredictionRule& rule) {
  if (trajectory.empty() || !std::isfinite(now)) return rule.stale_margin_max_m;
  const double beyond = now - trajectory.startTime() - rule.stale_margin_after_s;
  return beyond <= 0.0 ? 0.0
                       : std::min(rule.stale_margin_max_m, rule.stale_margin_rate_mps * beyond);
}

std::optional<Eigen::Vector3d> predictPosition(const Trajectory& trajectory, double t_abs) {
  if (unusable(trajectory, t_abs)) return std::nullopt;
  const double t_rel = std::clamp(t_abs - trajectory.startTime(), 0.0, trajectory.duration());
  return trajectory.position(t_rel);
}

Eigen::Vector3d predictVelocity(const Trajectory& trajectory, double t_abs) {
  if (unusable(trajectory, t_abs)) return Eigen::Vector3d::Zero();
  const double t_rel = t_abs - trajectory.startTime();
  if (t_rel < 0.0 || t_rel > trajectory.duration()) return Eigen::Vector3d::Zero();
  return trajectory.velocity(t_rel);
}

}  // namespace flip::planning
