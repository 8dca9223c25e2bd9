// The start condition of a run.
#include "flip/sim_world/readiness.hpp"

#include "flip/protocol/agent_status.hpp"

namespace flip::sim_world {

std::string ReadyCheck::summary() const {
  return "agents heard " + std::to_string(heard) + "/" + std::to_string(agents) + ", ready " +
         std::to_string(ready_agents) + "/" + std::to_string(agents) + ", recorder " +
         (recorder_matched ? "matched" : "not matched");
}

ReadyCheck checkReady(const AgentTracks& tracks, bool recorder_matched) {
  ReadyCheck c;
  c.agents = static_cast<uint32_t>(tracks.size());
  c.recorder_matched = recorder_matched;
  for (uint32_t id = 0; id < c.agents; ++id) {
    const AgentTrack& t = tracks.track(id);
    if (!t.heard) {
      continue;
    }
    ++c.heard;
    if (t.status == protocol::toCode(protocol::AgentStatus::kReady) &&
        t.neighbours + 1 == c.agents) {
      ++c.ready_agents;
    }
  }
  c.ready = c.agents > 0 && c.ready_agents == c.agents && recorder_matched;
  return c;
}

}  // namespace flip::sim_world
