// The fault the world assigned to this agent, as the agent acts it out (docs/runtime.md,
// "Faults"). Fed only by the world's kFault commands; pure (no DDS, no clock of its own).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <optional>

#include "flip/planning/trajectory.hpp"
#include "flip/protocol/messages.hpp"

namespace flip::agent {

class FaultState {
 public:
  // `fault` starts at sim time `start_s` (the command's sim_time) with the agent at `position`:
  // a wander's disc is centred there. Replaces any fault in force; kind kNone clears it.
  void assign(const protocol::Fault& fault, double start_s, const Eigen::Vector3d& position);
  // Ends a finite fault once `now` reaches start_s + duration_s; true on the call that ends it.
  bool expire(double now);

  protocol::FaultKind kind() const { return fault_.kind; }
  bool active() const { return fault_.kind != protocol::FaultKind::kNone; }
  // False while silent or crashed: the agent publishes nothing at all.
  bool publishes() const;
  // True when the planner runs (no fault, or ignore_formation).
  bool plans() const;
  // False while ignore_formation: the planner drops the formation term.
  bool formationEnabled() const { return fault_.kind != protocol::FaultKind::kIgnoreFormation; }

  // What the fault flies from `state` (p, v, a columns) at absolute time `t_start` for
  // `horizon_s`: a hover where it is, a constant drift, or the next wander hop (a new target of
  // the seeded stream at each call). nullopt when the agent plans (plans()) or keeps flying what
  // it flies (silent, crash).
  std::optional<planning::Trajectory> motion(const Eigen::Matrix3d& state, double t_start,
                                             double horizon_s);

 private:
  protocol::Fault fault_;
  double end_s_ = std::numeric_limits<double>::infinity();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::uint64_t wander_step_ = 0;
};

}  // namespace flip::agent
