// Other agents' predicted positions over one planning horizon, tabulated once per cycle so that the
// swarm-avoidance term only evaluates the polynomials of agents that can matter at a sample. Every
// neighbour with a valid trajectory is kept, however old: a stale one is held where its last
// trajectory leaves it, with the extra clearance staleMargin() owes it.
#pragma once

#include "flip/planning/prediction.hpp"

#include <Eigen/Core>

#include <cmath>

#include <vector>

namespace flip::planning {

class SwarmPredictor {
 public:
  struct Params {
    double table_dt_s = 0.2;  // spacing of the coarse position table used for culling, s
  };

  // Tabulates every usable neighbour over [t_begin, t_end] (absolute, s); t_begin is the planning
  // time. Neighbours with a null or invalid trajectory are skipped; stale ones are kept with
  // their margin (staleMargin at t_begin).
  void build(const std::vector<Neighbor>& neighbors, double t_begin, double t_end,
             const PredictionRule& rule, const Params& params);
  void build(const std::vector<Neighbor>& neighbors, double t_begin, double t_end,
             const PredictionRule& rule) {
    build(neighbors, t_begin, t_end, rule, Params{});
  }

  int usableCount() const { return static_cast<int>(agents_.size()); }
  int staleCount() const { return stale_count_; }   // of those, kept with a stale margin
  double maxMargin() const { return max_margin_; }  // the largest stale margin, m
  // Neighbours forEachNear visits (after keepNear; all usable ones before).
  int nearCount() const { return near_count_; }

  // Restricts forEachNear to the neighbours that come within `radius` of `guess` (an own
  // trajectory, absolute times) at the same time somewhere in the table window; the others are
  // visited only with include_far. The optimizer stays near its initial guess, and the final
  // check includes everybody, so a neighbour culled wrongly cannot go unnoticed.
  void keepNear(const Trajectory& guess, double radius);

  // Calls visit(slot, position, velocity, margin) for every neighbour whose predicted position at
  // t_abs can lie within `radius` + its margin of p (exact polynomial evaluation for those only).
  template <typename Visitor>
  void forEachNear(double t_abs, const Eigen::Vector3d& p, double radius, Visitor&& visit,
                   bool include_far = false) const;

 private:
  struct Agent {
    int slot = -1;
    const Trajectory* trajectory = nullptr;
    std::vector<Eigen::Vector3d> table;  // positions at t_begin_ + k * dt_ (nullopt -> NaN)
    double max_speed = 0.0;              // bound on |dp/dt| inside the table window
    double margin = 0.0;                 // extra clearance owed (staleMargin), m
  };
  std::vector<Agent> agents_;  // the first near_count_ are near (see keepNear)
  int near_count_ = 0;
  int stale_count_ = 0;
  double max_margin_ = 0.0;
  std::vector<Eigen::Vector3d> guess_;  // keepNear's own positions at the table times (reused)
  PredictionRule rule_;
  double t_begin_ = 0.0;
  double dt_ = 0.1;
};

template <typename Visitor>
void SwarmPredictor::forEachNear(double t_abs, const Eigen::Vector3d& p, double radius,
                                 Visitor&& visit, bool include_far) const {
  const double u = (t_abs - t_begin_) / dt_;
  const size_t count = include_far ? agents_.size() : static_cast<size_t>(near_count_);
  for (size_t i = 0; i < count; ++i) {
    const Agent& a = agents_[i];
    const int n = static_cast<int>(a.table.size());
    int k = static_cast<int>(std::floor(u + 0.5));
    k = k < 0 ? 0 : (k >= n ? n - 1 : k);
    const Eigen::Vector3d& q = a.table[k];
    if (!q.allFinite()) continue;  // silent at that time
    // The true position is within max_speed * |t - t_k| of the table entry.
    const double slack = a.max_speed * (std::abs(t_abs - (t_begin_ + k * dt_)));
    const double reach = radius + a.margin + slack;
    if ((q - p).squaredNorm() > reach * reach) continue;
    const auto pos = predictPosition(*a.trajectory, t_abs);
    if (!pos) continue;
    visit(a.slot, *pos, predictVelocity(*a.trajectory, t_abs), a.margin);
  }
}

}  // namespace flip::planning
