// The scenario's `network` section (docs/scenario_format.md) as flip::transport::NetworkEmulation,
// with the endpoints laid out as transport::RunLayout (agent i -> i, world N, recorder N + 1).
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/transport/link_model.hpp"
#include "flip/transport/participant.hpp"
#include "flip/transport/sender.hpp"

#include <cstdint>

namespace flip::scenario_network {

// Participant index of a concrete endpoint, or transport::kAnyParticipant for "*".
uint32_t participantIndex(const scenario::Endpoint& endpoint, uint32_t agent_count);

// One link: latency_ms / 1000 -> latency_mean_s, jitter_ms / 1000 -> latency_jitter_s, loss, and
// the Gilbert-Elliott chain (p_good_to_bad -> burst_enter, p_bad_to_good -> burst_exit,
// loss_in_bad -> burst_loss); no chain gives burst_enter = 0. Datagram order is kept.
transport::LinkParams toLinkParams(const scenario::LinkSpec& link);

// The whole section: the default link, the overrides as rules in file order (first match wins in
// both), the network seed. Enabled when any link is impaired. Errors are checkNetworkEmulation's
// (e.g. a burst that never ends), prefixed with "network: ".
Result<transport::NetworkEmulation> toNetworkEmulation(const scenario::NetworkSpec& network,
                                                       uint32_t agent_count);

// Shorthand for the run's scenario: toNetworkEmulation(scenario.network, agents.count).
Result<transport::NetworkEmulation> networkEmulationFor(const scenario::Scenario& scenario);

// network.endpoint_discovery resolved for a run of `agent_count` agents: auto is static from
// scenario::kStaticDiscoveryFromAgents agents up, simple below. Every process of a run resolves
// it from the same scenario, so they all use one protocol.
transport::EndpointDiscovery toEndpointDiscovery(scenario::EndpointDiscoveryMode mode,
                                                 int agent_count);
transport::EndpointDiscovery endpointDiscoveryFor(const scenario::Scenario& scenario);

}  // namespace flip::scenario_network
