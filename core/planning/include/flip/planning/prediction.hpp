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
  // stale: its agent is left out of the formation registration (a stale agent is an outlier
  // there), never out of collision avoidance. Agents replan about every second, so 3 s means
  // three missed broadcasts.
  double max_age_s = 3.0;
  // Extra clearance kept from a neighbour whose last trajectory is older than
  // stale_margin_after_s, growing with the age beyond it (m per s) up to stale_margin_max_m: the
  // older what is known of an agent, the less sure where it is. Agents replan every second, so a
  // trajectory older than 1.5 s means at least one broadcast of its agent was missed (a lossy
  // or slow network); without loss no trajectory gets that old and nobody is owed a margin.
  double stale_margin_after_s = 1.5;
  double stale_margin_rate_mps = 0.3;
  double stale_margin_max_m = 0.6;
};

// True when the trajectory may be used for the formation by a planner whose current time is
// `now`: not empty and started at most max_age_s before now.
bool isFresh(const Trajectory& trajectory, double now, const PredictionRule& rule);

// The extra clearance (m) owed to a neighbour whose last trajectory is `trajectory`: 0 up to
// stale_margin_after_s of age, then stale_margin_rate_mps per second beyond, at most
// stale_margin_max_m.
double staleMargin(const Trajectory& trajectory, double now, const PredictionRule& rule);

// Position at absolute time t_abs, or nullopt when the trajectory is empty or t_abs is not
// finite. Before its start the start position, past its end the end position: an agent holds
// where its last trajectory leaves it (committed trajectories end at rest, so the position and
// the velocity agree). The world samples ground truth by the same rule.
std::optional<Eigen::Vector3d> predictPosition(const Trajectory& trajectory, double t_abs);
// Velocity consistent with predictPosition (zero outside the trajectory's span).
Eigen::Vector3d predictVelocity(const Trajectory& trajectory, double t_abs);

// The largest distance between where `a` and where `b` put an agent over [t0, t1] (predictPosition
// sampled every dt and at t1): how wrong a receiver still holding `a` is once `b` replaced it.
// 0 when t1 < t0; infinity when either trajectory is empty or an argument is not finite.
double maxDivergence(const Trajectory& a, const Trajectory& b, double t0, double t1, double dt);

// The first sample time in [t0, t1] (every dt, and t1) at which agents flying `a` and `b` are
// closer than `distance`, or nullopt (also when either trajectory is empty).
std::optional<double> firstCloserThan(const Trajectory& a, const Trajectory& b, double t0,
                                      double t1, double dt, double distance);

// Another agent as the planner sees it: its formation slot and its last trajectory (not owned).
struct Neighbor {
  int slot = -1;  // index into the desired formation
  const Trajectory* trajectory = nullptr;
};

}  // namespace flip::planning
