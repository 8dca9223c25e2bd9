// Every process's DDS participant from the run's scenario: its index in the run layout, its name,
// the run's endpoint discovery and the scenario's emulated network. World, recorder, agents and
// tools all call participantConfigFor, so one run uses one protocol and impairs the same links.
#pragma once

#include <cstdint>

#include "flip/common/result.hpp"
#include "flip/protocol/link_model.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/transport/participant.hpp"

namespace flip::participant_setup {

// What a participant is in the run (protocol::RunLayout gives its participant index).
enum class Role : uint8_t {
  kAgent,     // index = agent id, participant index = agent id
  kWorld,     // index ignored, participant index = agents.count
  kRecorder,  // index ignored, participant index = agents.count + 1
  kTool,      // index = tool number k (hostile publisher, observers), agents.count + 2 + k
};
const char* toString(Role role);

// The participant of `role` (and `index`, see Role) in domain `domain` for the run of
// `scenario`: index, count and agents from the layout, name ("flip_agent_7", "flip_world",
// "flip_recorder", "flip_tool_0"), endpoint discovery and emulation from the scenario. Errors
// name the cause ("agent 20: not below agents.count 20", "network: ..."). The caller adds what
// only it knows (a log sink, the FLIP_DDS_* overrides of transport::overridesFromEnvironment).
Result<transport::ParticipantConfig> participantConfigFor(const scenario::Scenario& scenario,
                                                          Role role, uint32_t index,
                                                          uint32_t domain);

// Participant index of a concrete endpoint, or protocol::kAnyParticipant for "*".
uint32_t participantIndex(const scenario::Endpoint& endpoint, uint32_t agent_count);

// One link: latency_ms / 1000 -> latency_mean_s, jitter_ms / 1000 -> latency_jitter_s, loss, and
// the Gilbert-Elliott chain (p_good_to_bad -> burst_enter, p_bad_to_good -> burst_exit,
// loss_in_bad -> burst_loss); no chain gives burst_enter = 0. Datagram order is kept.
protocol::LinkParams toLinkParams(const scenario::LinkSpec& link);

// The whole network section: the default link, the overrides as rules in file order (first match
// wins in both), the network seed. Enabled when any link is impaired. Errors are
// checkNetworkEmulation's (e.g. a burst that never ends), prefixed with "network: ".
Result<protocol::NetworkEmulation> toNetworkEmulation(const scenario::NetworkSpec& network,
                                                      uint32_t agent_count);

// network.endpoint_discovery resolved for a run of `agent_count` agents: auto is static from
// scenario::kStaticDiscoveryFromAgents agents up, simple below.
transport::EndpointDiscovery toEndpointDiscovery(scenario::EndpointDiscoveryMode mode,
                                                 int agent_count);

}  // namespace flip::participant_setup
