// What an agent reports in PlannerStats::status of every trajectory it publishes (runtime
// protocol, docs/runtime.md). Values below 100 are flip::planning::PlanStatus of the last replan.
#pragma once

#include <cstdint>

namespace flip::protocol {

enum class AgentStatus : std::uint8_t {
  kPlanned = 0,          // 0..99: a replan ran; the value is its planning::PlanStatus
  kWaitingForMap = 100,  // before start: no obstacle map yet
  kReady = 101,          // before start: map built, hovering at the start position
  kAbnormal = 102,       // a fault is active: the trajectory is the fault's, not the planner's
  kStopped = 103,        // after a stop command: holding position
};

inline constexpr std::uint8_t toCode(AgentStatus s) { return static_cast<std::uint8_t>(s); }
inline constexpr bool isPlanStatusCode(std::uint8_t code) { return code < 100; }

}  // namespace flip::protocol
