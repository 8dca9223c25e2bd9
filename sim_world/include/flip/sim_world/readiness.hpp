// The start condition (docs/runtime.md, Start-up 3): every agent reports kReady with all N - 1
// neighbours (late joiners are neither awaited nor counted), and the recorder's ground-truth reader
// is matched.
#pragma once

#include "flip/sim_world/agent_tracks.hpp"

#include <cstdint>
#include <string>

namespace flip::sim_world {

struct ReadyCheck {
  bool ready = false;
  uint32_t agents = 0;        // N, less the late joiners
  uint32_t late_joiners = 0;  // agents that start during the flight
  uint32_t heard = 0;         // agents with any trajectory
  uint32_t ready_agents = 0;  // status kReady and neighbours == N - 1
  bool recorder_matched = false;
  // One line for the log: "agents heard 18/20, ready 12/20, recorder matched".
  std::string summary() const;
};

// `recorder_matched`: the recorder participant is discovered and the ground-truth writer has a
// matched reader.
ReadyCheck checkReady(const AgentTracks& tracks, bool recorder_matched);

}  // namespace flip::sim_world
