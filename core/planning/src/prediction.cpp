// The shared expiry and extrapolation rule for other agents' broadcast trajectories.
#include "flip/planning/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {
// Calls visit(t, pa, pb) at t0, t0 + dt, ... and t1 until it returns true; false if it never does.
template <typename Visit>
bool sampleBoth(const Trajectory& a, const Trajectory& b, double t0, double t1, double dt,
                Visit visit) {
  const int steps = static_cast<int>(std::ceil((t1 - t0) / dt - 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(t1, t0 + dt * k);
    if (visit(t, *predictPosition(a, t), *predictPosition(b, t))) return true;
  }
  return false;
}

bool windowUsable(const Trajectory& a, const Trajectory& b, double t0, double t1, double dt) {
  return !a.empty() && !b.empty() && std::isfinite(t0) && std::isfinite(t1) && dt > 0.0 &&
         std::isfinite(dt);
}
}  // namespace

double maxDivergence(const Trajectory& a, const Trajectory& b, double t0, double t1, double dt) {
  if (!windowUsable(a, b, t0, t1, dt)) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  if (t1 < t0) return worst;
  sampleBoth(a, b, t0, t1, dt, [&](double, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    worst = std::max(worst, (pa - pb).norm());
    return false;
  });
  return worst;
}

std::optional<double> firstCloserThan(const Trajectory& a, const Trajectory& b, double t0,
                                      double t1, double dt, double distance) {
  if (!windowUsable(a, b, t0, t1, dt) || t1 < t0) return std::nullopt;
  std::optional<double> first;
  sampleBoth(a, b, t0, t1, dt, [&](double t, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    if ((pa - pb).norm() >= distance) return false;
    first = t;
    return true;
  });
  return first;
}

}  // namespace flip::planning
