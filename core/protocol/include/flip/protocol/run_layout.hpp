// The participant indices of one run: agents first (an agent's index is its id), then the world,
// the recorder and any tools. The launcher assigns them; every process derives the same layout.
#pragma once

#include <cstdint>

namespace flip::protocol {

struct RunLayout {
  uint32_t agent_count = 0;
  uint32_t tool_count = 1;  // extra participants (hostile publisher, probes, a ROS 2 observer)

  uint32_t agentIndex(uint32_t agent_id) const { return agent_id; }
  uint32_t worldIndex() const { return agent_count; }
  uint32_t recorderIndex() const { return agent_count + 1; }
  uint32_t toolIndex(uint32_t k) const { return agent_count + 2 + k; }
  uint32_t participantCount() const { return agent_count + 2 + tool_count; }
};

}  // namespace flip::protocol
