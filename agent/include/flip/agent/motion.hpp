// Trajectory building blocks of the agent process (pure): hover, drift and wander motions for
// injected faults, and splicing the piece flown during the planning lead in front of a new plan.
#pragma once

#include "flip/planning/trajectory.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace flip::agent {

// One piece holding position p from absolute time t0 for `duration` seconds.
planning::Trajectory hoverTrajectory(const Eigen::Vector3d& p, double t0, double duration);

// One piece moving from p at constant velocity v from t0 for `duration` seconds.
planning::Trajectory driftTrajectory(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t0,
                                     double duration);

// A minimum-jerk piece from `state` (p, v, a columns) at t0 to a rest at `target`, taking the
// distance at `speed` (at least 1 s), followed by a hover at the target until t0 + duration.
planning::Trajectory restToRestTrajectory(const Eigen::Matrix3d& state,
                                          const Eigen::Vector3d& target, double speed, double t0,
                                          double duration);

// A wander target: uniform in a disc of `radius` around `centre` (same height), draw `k` of the
// stream `seed` (deterministic, platform independent).
Eigen::Vector3d wanderTarget(const Eigen::Vector3d& centre, double radius, std::uint64_t seed,
                             std::uint64_t k);

// The part of `traj` between absolute times t_from and t_to (clamped to its span; a hold piece
// covers any remainder) followed by `next`, which must start at t_to. Keeps what the agent flies
// during the planning lead inside the trajectory it publishes, so the published trajectory is
// valid from the planning instant on. Returns `next` unchanged when t_to - t_from is too short.
planning::Trajectory spliceLead(const planning::Trajectory& traj, double t_from, double t_to,
                                const planning::Trajectory& next);

}  // namespace flip::agent
