// The start condition of a run.
#include "flip/sim_world/readiness.hpp"

#include "flip/protocol/agent_status.hpp"

namespace flip::sim_world {

std::string ReadyCheck::summary() const {
  const std::string late =
      late_joiners > 0 ? " (" + std::to_string(late_joiners) + " join later)" : "";
  return "agents heard " + std::to_string(heard) + "/" + std::to_string(agents) + ", ready " +
         std::to_string(ready_agents) + "/" + std::to_string(agents) + ", recorder " +
         (recorder_matched ? "matched" : "not matched") + late;
}

ReadyCheck checkReady(const AgentTracks& tracks, bool recorder_matched) {
  ReadyCheck c;
  c.agents = static_cast<uint32_t>(tracks.size());
  c.recorder_matched = recorder_matched;
  // Late joiners are not awaited: they start during the flight.
  for (uint32_t id = 0; id < tracks.size(); ++id) {
    if (tracks.track(id).joins_late) --c.agents;
  }
  c.late_joiners = static_cast<uint32_t>(tracks.size()) - c.agents;
  for (uint32_t id = 0; id < tracks.size(); ++id) {
    const AgentTrack& t = tracks.track(id);
    if (!t.heard || t.joins_late) {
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
