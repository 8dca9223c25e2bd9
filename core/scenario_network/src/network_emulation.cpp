// Conversion of the scenario's network section into the transport's link rules.
#include "flip/scenario_network/network_emulation.hpp"

#include <utility>

namespace flip::scenario_network {

uint32_t participantIndex(const scenario::Endpoint& endpoint, uint32_t agent_count) {
  const transport::RunLayout layout{agent_count};
  switch (endpoint.kind) {
    case scenario::Endpoint::Kind::kAgent:
      return layout.agentIndex(static_cast<uint32_t>(endpoint.agent_id));
    case scenario::Endpoint::Kind::kWorld: return layout.worldIndex();
    case scenario::Endpoint::Kind::kRecorder: return layout.recorderIndex();
    case scenario::Endpoint::Kind::kAny: break;
  }
  return transport::kAnyParticipant;
}

transport::LinkParams toLinkParams(const scenario::LinkSpec& link) {
  transport::LinkParams params;
  params.latency_mean_s = link.latency_ms / 1000.0;
  params.latency_jitter_s = link.jitter_ms / 1000.0;
  params.loss = link.loss;
  if (link.gilbert_elliott) {
    params.burst_enter = link.gilbert_elliott->p_good_to_bad;
    params.burst_exit = link.gilbert_elliott->p_bad_to_good;
    params.burst_loss = link.gilbert_elliott->loss_in_bad;
  } else {
    params.burst_enter = 0.0;
  }
  params.keep_order = true;
  return params;
}

Result<transport::NetworkEmulation> toNetworkEmulation(const scenario::NetworkSpec& network,
                                                       uint32_t agent_count) {
  transport::NetworkEmulation emulation;
  emulation.seed = network.seed;
  emulation.defaults = toLinkParams(network.default_link);
  emulation.enabled = emulation.defaults.impaired();
  for (const scenario::LinkOverride& link : network.links) {
    transport::LinkRule rule;
    rule.from = participantIndex(link.from, agent_count);
    rule.to = participantIndex(link.to, agent_count);
    rule.params = toLinkParams(link.link);
    emulation.enabled = emulation.enabled || rule.params.impaired();
    emulation.rules.push_back(std::move(rule));
  }
  if (Status s = transport::checkNetworkEmulation(emulation); !s) {
    return Error{"network: " + s.error().message};
  }
  return emulation;
}

Result<transport::NetworkEmulation> networkEmulationFor(const scenario::Scenario& scenario) {
  return toNetworkEmulation(scenario.network, static_cast<uint32_t>(scenario.agents.count));
}

transport::EndpointDiscovery toEndpointDiscovery(scenario::EndpointDiscoveryMode mode,
                                                 int agent_count) {
  return scenario::resolveEndpointDiscovery(mode, agent_count) ==
                 scenario::EndpointDiscoveryMode::kStatic
             ? transport::EndpointDiscovery::kStatic
             : transport::EndpointDiscovery::kSimple;
}

transport::EndpointDiscovery endpointDiscoveryFor(const scenario::Scenario& scenario) {
  return toEndpointDiscovery(scenario.network.endpoint_discovery, scenario.agents.count);
}

}  // namespace flip::scenario_network
