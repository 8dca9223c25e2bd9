// The desired formation of a scenario as the planner's point set: every process of a run derives
// the same one from the same file (docs/runtime.md).
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/scenario.hpp"

#include <Eigen/Core>

namespace flip::scenario {

// 3 x count, one column per agent id, metres, centroid at the origin (planning::makeFormation).
Result<Eigen::Matrix3Xd> desiredFormation(const FormationSpec& formation, int count);

// Agent i's start and goal positions: the formation centred at start_center / goal_center.
Eigen::Vector3d startPosition(const AgentsSpec& agents, const Eigen::Matrix3Xd& desired, int agent);
Eigen::Vector3d goalPosition(const Eigen::Vector3d& goal_center, const Eigen::Matrix3Xd& desired,
                             int agent);

}  // namespace flip::scenario
