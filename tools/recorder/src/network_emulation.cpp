// Scenario network section -> transport::NetworkEmulation (mapping of docs/scenario_format.md).
#include "flip/recorder/network_emulation.hpp"

namespace flip::recorder {

transport::LinkParams linkParams(const scenario::LinkSpec& link) {
  transport::LinkParams p;
  p.latency_mean_s = link.latency_ms / 1000.0;
  p.latency_jitter_s = link.jitter_ms / 1000.0;
  p.loss = link.loss;
  if (link.gilbert_elliott) {
    p.burst_enter = link.gilbert_elliott->p_good_to_bad;
    p.burst_exit = link.gilbert_elliott->p_bad_to_good;
    p.burst_loss = link.gilbert_elliott->loss_in_bad;
  }
  return p;
}

uint32_t participantIndex(const scenario::Endpoint& endpoint, int agents) {
  const auto n = static_cast<uint32_t>(agents);
  switch (endpoint.kind) {
    case scenario::Endpoint::Kind::kAgent: return static_cast<uint32_t>(endpoint.agent_id);
    case scenario::Endpoint::Kind::kWorld: return n;
    case scenario::Endpoint::Kind::kRecorder: return n + 1;
    case scenario::Endpoint::Kind::kAny: return transport::kAnyParticipant;
  }
  return transport::kAnyParticipant;
}

transport::NetworkEmulation networkEmulation(const scenario::Scenario& scenario) {
  transport::NetworkEmulation e;
  const int n = scenario.agents.count;
  e.seed = scenario.network.seed;
  e.defaults = linkParams(scenario.network.default_link);
  e.enabled = e.defaults.impaired();
  for (const scenario::LinkOverride& o : scenario.network.links) {
    transport::LinkRule rule;
    rule.from = participantIndex(o.from, n);
    rule.to = participantIndex(o.to, n);
    rule.params = linkParams(o.link);
    e.enabled = e.enabled || rule.params.impaired();
    e.rules.push_back(rule);
  }
  return e;
}

}  // namespace flip::recorder
