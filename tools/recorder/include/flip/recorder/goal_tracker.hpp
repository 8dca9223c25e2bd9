// The goal and desired formation the swarm is flying to, as goal and formation change commands
// take effect on the sim clock, and how many agents reached their own goal (docs/runtime.md).
#pragma once

#include "flip/protocol/messages.hpp"
#include "flip/scenario/formation.hpp"

#include <Eigen/Core>

#include <vector>

namespace flip::recorder {

enum class CommandOutcome {
  kQueued,        // a goal or formation change, applied once advanceTo reaches its sim_time
  kIgnored,       // not a goal or formation change (start, stop, fault)
  kBadFormation,  // a formation change whose point count differs from the agent count, or
                  // with a non-finite point (nothing queued)
  kBadGoal,       // a goal change with a non-finite goal (nothing queued)
};
const char* toString(CommandOutcome outcome);

// What advanceTo changed.
struct GoalChange {
  bool goal = false;       // the goal centre changed
  bool formation = false;  // the desired formation changed
};

// Agent i's goal is goalCenter() + desired().col(i) (scenario::goalPosition); the scenario's
// desired formation comes from scenario::desiredFormation.
class GoalTracker {
 public:
  // desired: 3 x N, centroid frame, column i = agent i.
  GoalTracker(const Eigen::Vector3d& goal_center, Eigen::Matrix3Xd desired);

  CommandOutcome add(const protocol::Command& command);
  // Applies the queued commands with sim_time <= t, in sim_time order (ties: arrival order).
  GoalChange advanceTo(double t);

  const Eigen::Vector3d& goalCenter() const { return goal_center_; }
  const Eigen::Matrix3Xd& desired() const { return desired_; }
  Eigen::Vector3d goalOf(int agent) const {
    return scenario::goalPosition(goal_center_, desired_, agent);
  }
  int agents() const { return static_cast<int>(desired_.cols()); }
  int changes() const { return changes_; }  // commands applied so far
  size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    double sim_time = 0.0;
    bool has_goal = false;
    Eigen::Vector3d goal = Eigen::Vector3d::Zero();
    bool has_formation = false;
    Eigen::Matrix3Xd formation;
  };

  Eigen::Vector3d goal_center_;
  Eigen::Matrix3Xd desired_;
  std::vector<Pending> pending_;  // sorted by sim_time, stable
  int changes_ = 0;
};

struct GoalReach {
  int normal_agents = 0;  // agents in the sample without the abnormal flag (down ones count)
  int reached = 0;        // of those, within the tolerance of their own goal
  // Per agent id (size N): distance to its own goal (m); NaN when absent from the sample.
  std::vector<double> distance_m;
};

// Agents of `sample` that are normal and within tolerance_m of their goal. Ids >= N are ignored.
GoalReach goalReach(const protocol::GroundTruth& sample, const GoalTracker& goals,
                    double tolerance_m = 0.5);

}  // namespace flip::recorder
