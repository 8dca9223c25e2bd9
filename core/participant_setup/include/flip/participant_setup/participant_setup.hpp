// Every process's DDS participant from the run's scenario: its index in the run layout, its name,
// the run's endpoint discovery and the scenario's emulated network. World, recorder, agents and
// tools all call participantConfigFor, so one run uses one protocol and impairs the same links.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "flip/common/result.hpp"
#include "flip/protocol/link_model.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/security/documents.hpp"
#include "flip/security/security_dir.hpp"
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
// "flip_recorder", "flip_tool_0"), endpoint discovery and emulation from the scenario, and for a
// secured scenario its identity's files in <run_dir>/security. Errors name the cause ("agent 20:
// not below agents.count 20", "network: ...", "security: ..."). The caller adds what only it
// knows (a log sink, the FLIP_DDS_* overrides of transport::overridesFromEnvironment).
Result<transport::ParticipantConfig> participantConfigFor(
    const scenario::Scenario& scenario, Role role, uint32_t index, uint32_t domain,
    const std::filesystem::path& run_dir = {});

// The name (participant name and certificate CN) of participant `participant_index` of a run
// of `agent_count` agents: "flip_agent_7", "flip_world", "flip_recorder", "flip_tool_0".
std::string participantName(uint32_t participant_index, uint32_t agent_count);

// One identity per participant of the run's layout, granting exactly the role's topics: an agent
// publishes trajectories and subscribes trajectories, clock, map and commands; the world
// publishes the topics whose PublisherRole is the world's (clock, ground truth, map, events,
// commands) and subscribes trajectories; the recorder and the tools subscribe everything and
// publish nothing.
std::vector<security::Identity> runIdentities(uint32_t agent_count);

// The transport's SecurityConfig for identity `name` of `dir`, knowing every participant of the
// run's layout (`agent_count` agents) by the identity tag of its certificate in `dir`. Errors name
// the file ("security: <dir>/flip_agent_3_cert.pem: cannot open the certificate").
Result<transport::SecurityConfig> securityConfigFor(const security::SecurityDir& dir,
                                                    const std::string& name, uint32_t agent_count);

// Participant index of a concrete endpoint, or protocol::kAnyParticipant for "*".
uint32_t participantIndex(const scenario::Endpoint& endpoint, uint32_t agent_count);

// One link: latency_ms / 1000 -> latency_mean_s, jitter_ms / 1000 -> latency_jitter_s, loss, and
// the Gilbert-Elliott chain (p_good_to_bad -> burst_enter, p_bad_to_good -> burst_exit,
// loss_in_bad -> burst_loss); no chain gives burst_enter = 0. Datagram order is kept.
protocol::LinkParams toLinkParams(const scenario::LinkSpec& link);

// The whole network section: the default link, the overrides as rules in file order (first match
// wins in both), the network seed. Enabled when any link is impaired. Errors are
// checkNetworkEmulation's (e.g. a burst that never ends), prefixed with "network: ".
// Latency and jitter are sim time: a clock at real_time_factor r holds a datagram 1/r of the
// scenario's latency in wall time, so a sweep at r = 4 sees the network a real-time flight sees.
// Lockstep runs keep wall time (their clock has no fixed rate).
void scaleLatencyToWallTime(protocol::NetworkEmulation& emulation, double real_time_factor);

Result<protocol::NetworkEmulation> toNetworkEmulation(const scenario::NetworkSpec& network,
                                                      uint32_t agent_count);

// network.endpoint_discovery resolved for a run of `agent_count` agents: auto is static from
// scenario::kStaticDiscoveryFromAgents agents up, simple below, and static in a secured run.
transport::EndpointDiscovery toEndpointDiscovery(scenario::EndpointDiscoveryMode mode,
                                                 int agent_count, bool secured = false);

}  // namespace flip::participant_setup
