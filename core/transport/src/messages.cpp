// Names of the message enums, for logs and reports.
#include "flip/transport/messages.hpp"

namespace flip::transport {

const char* toString(EventKind kind) {
  switch (kind) {
    case EventKind::kCollisionObstacle:
      return "collision_obstacle";
    case EventKind::kCollisionAgent:
      return "collision_agent";
    case EventKind::kFaultStart:
      return "fault_start";
    case EventKind::kFaultEnd:
      return "fault_end";
    case EventKind::kAgentUp:
      return "agent_up";
    case EventKind::kAgentDown:
      return "agent_down";
  }
  return "unknown";
}

const char* toString(FaultType type) {
  switch (type) {
    case FaultType::kNone:
      return "none";
    case FaultType::kHover:
      return "hover";
    case FaultType::kDrift:
      return "drift";
    case FaultType::kWander:
      return "wander";
    case FaultType::kIgnoreFormation:
      return "ignore_formation";
    case FaultType::kWrongTrajectory:
      return "wrong_trajectory";
    case FaultType::kSilent:
      return "silent";
    case FaultType::kCrash:
      return "crash";
  }
  return "unknown";
}

const char* toString(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStart:
      return "start";
    case CommandKind::kGoalChange:
      return "goal_change";
    case CommandKind::kFormationChange:
      return "formation_change";
    case CommandKind::kFault:
      return "fault";
    case CommandKind::kStop:
      return "stop";
  }
  return "unknown";
}

}  // namespace flip::transport
