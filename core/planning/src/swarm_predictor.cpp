// Coarse position tables of the neighbours for cheap spatial culling in the swarm term.
#include "flip/planning/swarm_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flip::planning {

void SwarmPredictor::build(const std::vector<Neighbor>& neighbors, double t_begin, double t_end,
                           const PredictionRule& rule, const Params& params) {
  agents_.clear();
  near_count_ = 0;
  stale_count_ = 0;
  max_margin_ = 0.0;
  rule_ = rule;
  t_begin_ = t_begin;
  dt_ = params.table_dt_s > 1e-3 ? params.table_dt_s : 0.1;
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || t_end < t_begin) return;
  const int n = static_cast<int>(std::ceil((t_end - t_begin) / dt_)) + 1;
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (const Neighbor& nb : neighbors) {
    if (nb.trajectory == nullptr || nb.trajectory->check() != TrajectoryCheck::kOk) continue;
    Agent a;
    a.slot = nb.slot;
    a.trajectory = nb.trajectory;
    a.margin = staleMargin(*nb.trajectory, t_begin, rule);
    a.table.resize(n);
    bool any = false;
    for (int k = 0; k < n; ++k) {
      const double t = t_begin + k * dt_;
      const auto pos = predictPosition(*nb.trajectory, t);
      a.table[k] = pos ? *pos : nan;
      any = any || pos.has_value();
      if (!pos) continue;
      a.max_speed = std::max(a.max_speed, predictVelocity(*nb.trajectory, t).norm());
      if (k > 0 && a.table[k - 1].allFinite()) {
        a.max_speed = std::max(a.max_speed, (a.table[k] - a.table[k - 1]).norm() / dt_);
      }
    }
    if (!any) continue;
    // Speed sampled every dt can miss a peak in between: a relative and an absolute margin (the
    // cull radius error is at most max_speed * dt / 2, a few centimetres).
    a.max_speed = a.max_speed * 1.2 + 0.5;
    if (!isFresh(*nb.trajectory, t_begin, rule)) ++stale_count_;
    max_margin_ = std::max(max_margin_, a.margin);
    agents_.push_back(std::move(a));
  }
  near_count_ = static_cast<int>(agents_.size());
}

void SwarmPredictor::keepNear(const Trajectory& guess, double radius) {
  if (guess.empty()) return;
  const size_t n = agents_.empty() ? 0 : agents_.front().table.size();
  guess_.resize(n);
  for (size_t k = 0; k < n; ++k) guess_[k] = guess.positionAt(t_begin_ + k * dt_);
  auto isNear = [&](const Agent& a) {
    const double r2 = (radius + a.margin) * (radius + a.margin);
    for (size_t k = 0; k < n; ++k) {
      if (a.table[k].allFinite() && (guess_[k] - a.table[k]).squaredNorm() <= r2) return true;
    }
    return false;
  };
  const auto middle = std::stable_partition(agents_.begin(), agents_.end(), isNear);
  near_count_ = static_cast<int>(middle - agents_.begin());
}

}  // namespace flip::planning
