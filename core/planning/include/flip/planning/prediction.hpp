// How an agent predicts another agent's position from its last broadcast trajectory: one expiry and
// extrapolation rule shared by OFPS, swarm avoidance and the formation-error evaluation.
#pragma once

#include "flip/planning/trajectory.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace flip::planning {

struct PredictionRule {
  // A trajectory older than this (query time minus its start time, s) is treated as silent: the
  // agent is left out. Agents replan about every second, so 3 s means three missed broadcasts.
  double max_age_s = 3.0;
  // Past the trajectory's end, positions follow the end velocity for at most this long (s), then
  // hold. Keeps a late agent plausible without letting it drift off.
  double max_extrapolation_s = 0.5;
};

// Position at absolute time t_abs, or nullopt when the trajectory is empty or stale.
std::optional<Eigen::Vector3d> predictPosition(const Trajectory& trajectory, double t_abs,
                                               const PredictionRule& rule);
// Velocity consistent with predictPosition (zero while holding).
Eigen::Vector3d predictVelocity(const Trajectory& trajectory, double t_abs, const PredictionRule& rule);

// Another agent as the planner sees it: its formation slot and its last trajectory (not owned).
struct Neighbor {
  int slot = -1;                         // index into the desired formation
  const Trajectory* trajectory = nullptr;
};

}  // namespace flip::planning
