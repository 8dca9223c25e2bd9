// Names of the message enums, for logs and reports.
#include "flip/protocol/messages.hpp"

#include <array>
#include <utility>

namespace flip::protocol {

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

namespace {

constexpr std::array<std::pair<FaultKind, const char*>, 7> kFaultNames{{
    {FaultKind::kNone, "none"},
    {FaultKind::kHover, "hover"},
    {FaultKind::kDrift, "drift"},
    {FaultKind::kWander, "wander"},
    {FaultKind::kIgnoreFormation, "ignore_formation"},
    {FaultKind::kSilent, "silent"},
    {FaultKind::kCrash, "crash"},
}};

}  // namespace

const char* toString(FaultKind kind) {
  for (const auto& [k, name] : kFaultNames) {
    if (k == kind) {
      return name;
    }
  }
  return "unknown";
}

std::optional<FaultKind> faultKindFromString(std::string_view name) {
  for (const auto& [k, text] : kFaultNames) {
    if (name == text) {
      return k;
    }
  }
  return std::nullopt;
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

}  // namespace flip::protocol
