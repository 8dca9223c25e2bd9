// Goal and formation changes on the sim clock, and the agents that reached their own goal.
#include "flip/recorder/goal_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flip::recorder {

const char* toString(CommandOutcome outcome) {
  switch (outcome) {
    case CommandOutcome::kQueued:
      return "queued";
    case CommandOutcome::kIgnored:
      return "ignored";
    case CommandOutcome::kBadFormation:
      return "bad_formation";
    case CommandOutcome::kBadGoal:
      return "bad_goal";
  }
  return "unknown";
}

GoalTracker::GoalTracker(const Eigen::Vector3d& goal_center, Eigen::Matrix3Xd desired)
    : goal_center_(goal_center), desired_(std::move(desired)) {}

CommandOutcome GoalTracker::add(const protocol::Command& command) {
  Pending p;
  p.sim_time = command.sim_time;
  if (command.kind == protocol::CommandKind::kGoalChange) {
    if (!command.goal.allFinite()) return CommandOutcome::kBadGoal;
    p.has_goal = true;
    p.goal = command.goal;
  } else if (command.kind == protocol::CommandKind::kFormationChange) {
    const bool finite = std::all_of(command.formation.begin(), command.formation.end(),
                                    [](const Eigen::Vector3d& q) { return q.allFinite(); });
    if (command.formation.size() != static_cast<size_t>(agents()) || !finite) {
      return CommandOutcome::kBadFormation;
    }
    p.has_formation = true;
    p.formation.resize(3, agents());
    for (int i = 0; i < agents(); ++i)
      p.formation.col(i) = command.formation[static_cast<size_t>(i)];
  } else {
    return CommandOutcome::kIgnored;
  }
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), p.sim_time,
                                   [](double t, const Pending& q) { return t < q.sim_time; });
  pending_.insert(at, std::move(p));
  return CommandOutcome::kQueued;
}

GoalChange GoalTracker::advanceTo(double t) {
  GoalChange change;
  size_t applied = 0;
  for (; applied < pending_.size() && pending_[applied].sim_time <= t; ++applied) {
    Pending& p = pending_[applied];
    if (p.has_goal) {
      goal_center_ = p.goal;
      change.goal = true;
    }
    if (p.has_formation) {
      desired_ = std::move(p.formation);
      change.formation = true;
    }
    ++changes_;
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(applied));
  return change;
}

GoalReach goalReach(const protocol::GroundTruth& sample, const GoalTracker& goals,
                    double tolerance_m) {
  GoalReach r;
  const int n = goals.agents();
  r.distance_m.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
  std::vector<uint8_t> flags(static_cast<size_t>(n), 0);
  for (const protocol::AgentState& a : sample.agents) {
    if (a.id >= static_cast<uint32_t>(n)) continue;
    r.distance_m[a.id] = (a.position - goals.goalOf(static_cast<int>(a.id))).norm();
    flags[a.id] = a.flags;
  }
  for (int i = 0; i < n; ++i) {
    const double d = r.distance_m[static_cast<size_t>(i)];
    // An agent at its goal has reached it whatever its liveness: down means its broadcasts
    // stopped (or were lost), not that it is anywhere else. Abnormal ones (faults, crashes)
    // have no goal to reach.
    const bool normal = (flags[static_cast<size_t>(i)] & protocol::kAgentAbnormal) == 0;
    if (std::isnan(d) || !normal) continue;
    ++r.normal_agents;
    if (d <= tolerance_m) ++r.reached;
  }
  return r;
}

}  // namespace flip::recorder
