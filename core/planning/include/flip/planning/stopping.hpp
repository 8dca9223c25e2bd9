// The trajectory of an agent that has no valid plan: a smooth stop from its current state, then a
// hold at rest. What an agent flies (and broadcasts) when planning fails, so the others avoid
// where it really goes (docs/planner.md, "When planning fails"). Pure.
#pragma once

#include <Eigen/Core>

#include "flip/planning/trajectory.hpp"

namespace flip::planning {

struct StopLimits {
  double max_acc = 6.0;    // m/s^2: the stop's deceleration stays near or below this
  double max_jerk = 20.0;  // m/s^3: and its jerk near or below this
  double min_duration_s = 0.5;
};

// One quintic piece from `state` (p, v, a columns) at absolute time t0 to rest at the point the
// natural stop reaches (p + v T / 2 + a T^2 / 12), with T the shortest of min_duration_s,
// sqrt(6 |v| / max_jerk) and (1.5 |v| + |a| T) / max_acc that keep the limits, then a hold of
// hold_s there.
// `end_offset` moves the rest point (an evasive stop: to the side, up, down or back).
Trajectory stoppingTrajectory(const Eigen::Matrix3d& state, double t0, const StopLimits& limits,
                              double hold_s,
                              const Eigen::Vector3d& end_offset = Eigen::Vector3d::Zero());

}  // namespace flip::planning
