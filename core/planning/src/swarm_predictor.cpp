// Coarse position tables of the neighbours for cheap spatial culling in the swarm term.
#include "flip/planning/swarm_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flip::planning {

void SwarmPredictor::build(const std::vector<Neighbor>& neighbors, double t_begin, double t_end,
                           const PredictionRule& rule, const Params& params) {
  agents_.clear();
  rule_ = rule;
  t_begin_ = t_begin;
  dt_ = params.table_dt_s > 1e-3 ? params.table_dt_s : 0.1;
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || t_end < t_begin) return;
  const int n = static_cast<int>(std::ceil((t_end - t_begin) / dt_)) + 1;
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (const Neighbor& nb : neighbors) {
    if (nb.trajectory == nullptr || nb.trajectory->check() != TrajectoryCheck::kOk) continue;
    if (!isFresh(*nb.trajectory, t_begin, rule)) continue;  // silent at the planning time
    Agent a;
    a.slot = nb.slot;
    a.trajectory = nb.trajectory;
    a.table.resize(n);
    bool any = false;
    for (int k = 0; k < n; ++k) {
      const auto pos = predictPosition(*nb.trajectory, t_begin + k * dt_, rule);
      a.table[k] = pos ? *pos : nan;
      any = any || pos.has_value();
      if (k > 0 && pos && a.table[k - 1].allFinite()) {
        a.max_speed = std::max(a.max_speed, (a.table[k] - a.table[k - 1]).norm() / dt_);
      }
    }
    if (!any) continue;
    // The table's finite differences underestimate peak speed between entries; also bound it with
    // the trajectory's own sampled maximum.
    a.max_speed = std::max(a.max_speed, nb.trajectory->extremes(dt_).max_speed) * 1.05 + 1e-3;
    agents_.push_back(std::move(a));
  }
}

}  // namespace flip::planning
