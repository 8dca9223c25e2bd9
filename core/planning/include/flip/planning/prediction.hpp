// How an agent predicts another agent's position from its last broadcast trajectory: one expiry and
// extrapolation rule shared by OFPS, swarm avoidance and the formation-error evaluation.
#pragma once

#include "flip/planning/trajectory.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace flip::planning {

struct PredictionRule {
  // A trajectory older than this at the receiver's planning time (now minus its start time, s) is
  // treated as silent: the agent is left out of the whole cycle. Agents replan about every second,
  // so 3 s means three missed broadcasts.
  double max_age_s = 3.0;
  // Past the trajectory's end, positions follow the end velocity for at most this long (s), then
  // hold. Keeps a late agent plausible without letting it drift off.
  double max_extrapolation_s = 0.5;
};

// True when the trajectory may be used by a planner whose current time is `now`: not empty and
// started at most max_age_s before now.
bool isFresh(const Trajectory& trajectory, double now, const PredictionRule& rule);

// Position at absolute time t_abs (any time on the horizon; past the end per the rule), or nullopt
// when the trajectory is empty or t_abs is not finite. Freshness is the caller's isFresh() check.
std::optional<Eigen::Vector3d> predictPosition(const Trajectory& trajectory, double t_abs,
                                               const PredictionRule& rule);
// Velocity consistent with predictPosition (zero while holding).
Eigen::Vector3d predictVelocity(const Trajectory& trajectory, double t_abs,
                                const PredictionRule& rule);

// Another agent as the planner sees it: its formation slot and its last trajectory (not owned).
struct Neighbor {
  int slot = -1;  // index into the desired formation
  const Trajectory* trajectory = nullptr;
};

}  // namespace flip::planning
