// The end of a flight: duration, or every normal agent settled at its goal.
#include "flip/sim_world/finish.hpp"

#include <cmath>

namespace flip::sim_world {

const char* toString(FinishReason reason) {
  switch (reason) {
    case FinishReason::kNotYet:
      return "not_yet";
    case FinishReason::kDuration:
      return "duration";
    case FinishReason::kGoalsReached:
      return "goals_reached";
  }
  return "unknown";
}

FinishReason FinishCondition::update(double now, const std::vector<protocol::AgentState>& agents,
                                     const Goals& goals, bool schedule_pending) {
  // Half a microsecond of slack: now = tick / tick_hz may land just below duration_s.
  if (now >= params_.duration_s - 5e-7) {
    return FinishReason::kDuration;
  }
  int normal = 0;
  bool all_there = true;
  for (const protocol::AgentState& a : agents) {
    if ((a.flags & (protocol::kAgentAbnormal | protocol::kAgentDown)) != 0 ||
        static_cast<Eigen::Index>(a.id) >= goals.formation.cols()) {
      continue;
    }
    ++normal;
    if ((a.position - goals.goalOf(a.id)).norm() > params_.goal_tolerance_m) {
      all_there = false;
      break;
    }
  }
  if (normal == 0 || !all_there || schedule_pending) {
    at_goal_since_ = std::numeric_limits<double>::quiet_NaN();
    return FinishReason::kNotYet;
  }
  if (std::isnan(at_goal_since_)) {
    at_goal_since_ = now;
  }
  return now - at_goal_since_ >= params_.hold_s - 5e-7 ? FinishReason::kGoalsReached
                                                       : FinishReason::kNotYet;
}

}  // namespace flip::sim_world
