// This agent's task as the world's commands shape it (docs/runtime.md, "Commands"): started or
// stopped, the formation's goal centre and desired shape, and the fault it acts out. Pure: the
// agent node feeds it every command it takes.
#pragma once

#include <Eigen/Core>

#include <cstdint>

#include "flip/agent/fault_state.hpp"
#include "flip/protocol/messages.hpp"

namespace flip::agent {

class Mission {
 public:
  // `desired`: the formation (one column per agent id, centroid frame); `goal_centre`: where
  // its centroid should end, world frame.
  Mission(uint32_t self, Eigen::Matrix3Xd desired, const Eigen::Vector3d& goal_centre);

  // Applies `command` when it targets this agent or every agent; `position` is where the agent is
  // now (a fault starts there). Returns false for a command meant for another agent or one that
  // changes nothing (a formation with the wrong number of points).
  bool apply(const protocol::Command& command, const Eigen::Vector3d& position);
  // The clock runs: the start, even if the kStart command was lost.
  void start() { started_ = true; }

  bool started() const { return started_; }
  bool stopped() const { return stopped_; }
  const Eigen::Matrix3Xd& desired() const { return desired_; }
  // This agent's own goal: its slot of the formation at the goal centre.
  Eigen::Vector3d goal() const { return goal_centre_ + desired_.col(self_); }
  FaultState& fault() { return fault_; }
  const FaultState& fault() const { return fault_; }

 private:
  uint32_t self_;
  Eigen::Matrix3Xd desired_;
  Eigen::Vector3d goal_centre_;
  bool started_ = false;
  bool stopped_ = false;
  FaultState fault_;
};

}  // namespace flip::agent
