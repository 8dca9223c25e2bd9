// Commands applied to the agent's task.
#include "flip/agent/mission.hpp"

#include <utility>

namespace flip::agent {

Mission::Mission(uint32_t self, Eigen::Matrix3Xd desired, const Eigen::Vector3d& goal_centre)
    : self_(self), desired_(std::move(desired)), goal_centre_(goal_centre) {}

bool Mission::apply(const protocol::Command& c, const Eigen::Vector3d& position) {
  if (c.target != protocol::kNoAgent && c.target != self_) {
    return false;
  }
  switch (c.kind) {
    case protocol::CommandKind::kStart:
      started_ = true;
      return true;
    case protocol::CommandKind::kGoalChange:
      goal_centre_ = c.goal;
      return true;
    case protocol::CommandKind::kFormationChange:
      if (static_cast<Eigen::Index>(c.formation.size()) != desired_.cols()) {
        return false;
      }
      for (Eigen::Index i = 0; i < desired_.cols(); ++i) {
        desired_.col(i) = c.formation[static_cast<size_t>(i)];
      }
      return true;
    case protocol::CommandKind::kFault:
      fault_.assign(c.fault, c.sim_time, position);
      return true;
    case protocol::CommandKind::kStop:
      stopped_ = true;
      return true;
  }
  return false;
}

}  // namespace flip::agent
