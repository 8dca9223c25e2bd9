// The scenario's run layout, endpoint discovery and network section as a ParticipantConfig.
#include "flip/participant_setup/participant_setup.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <utility>

#include "flip/protocol/run_layout.hpp"
#include "flip/security/identity_tag.hpp"
#include "flip/transport/topics.hpp"

namespace flip::participant_setup {

const char* toString(Role role) {
  switch (role) {
    case Role::kAgent:
      return "agent";
    case Role::kWorld:
      return "world";
    case Role::kRecorder:
      return "recorder";
    case Role::kTool:
      return "tool";
  }
  return "unknown";
}

Result<transport::ParticipantConfig> participantConfigFor(const scenario::Scenario& scenario,
                                                          Role role, uint32_t index,
                                                          uint32_t domain,
                                                          const std::filesystem::path& run_dir) {
  const auto agents = static_cast<uint32_t>(scenario.agents.count);
  const protocol::RunLayout layout{agents};
  transport::ParticipantConfig config;
  config.domain_id = domain;
  config.participant_count = layout.participantCount();
  config.agent_count = agents;
  config.hosts = scenario.network.hosts;
  switch (role) {
    case Role::kAgent:
      if (index >= agents) {
        return Error{"agent " + std::to_string(index) + ": not below agents.count " +
                     std::to_string(agents)};
      }
      config.participant_index = layout.agentIndex(index);
      config.name = "flip_agent_" + std::to_string(index);
      break;
    case Role::kWorld:
      config.participant_index = layout.worldIndex();
      config.name = "flip_world";
      break;
    case Role::kRecorder:
      config.participant_index = layout.recorderIndex();
      config.name = "flip_recorder";
      break;
    case Role::kTool:
      if (index >= layout.tool_count) {
        return Error{"tool " + std::to_string(index) + ": the run layout has " +
                     std::to_string(layout.tool_count) + " tool slot(s)"};
      }
      config.participant_index = layout.toolIndex(index);
      config.name = "flip_tool_" + std::to_string(index);
      break;
  }
  Result<protocol::NetworkEmulation> emulation = toNetworkEmulation(scenario.network, agents);
  if (!emulation) {
    return emulation.error();
  }
  config.emulation = std::move(*emulation);
  if (!scenario.world.clock.lockstep) {
    scaleLatencyToWallTime(config.emulation, scenario.world.clock.real_time_factor);
  }
  config.endpoint_discovery = toEndpointDiscovery(scenario.network.endpoint_discovery,
                                                  scenario.agents.count, scenario.security);
  if (scenario.security) {
    if (run_dir.empty()) {
      return Error{"security: a secured run needs its run directory (--run-dir) for its keys"};
    }
    Result<transport::SecurityConfig> security =
        securityConfigFor(security::SecurityDir::ofRun(run_dir), config.name, agents);
    if (!security) {
      return security.error();
    }
    config.security = std::move(*security);
  }
  return config;
}

std::string participantName(uint32_t participant_index, uint32_t agent_count) {
  const protocol::RunLayout layout{agent_count};
  if (participant_index < agent_count) {
    return "flip_agent_" + std::to_string(participant_index);
  }
  if (participant_index == layout.worldIndex()) {
    return "flip_world";
  }
  if (participant_index == layout.recorderIndex()) {
    return "flip_recorder";
  }
  return "flip_tool_" + std::to_string(participant_index - layout.toolIndex(0));
}

std::vector<security::Identity> runIdentities(uint32_t agent_count) {
  using transport::topicName;
  const std::string trajectory = topicName<protocol::AgentTrajectory>();
  std::vector<std::string> agent_topics;
  std::vector<std::string> world_topics;
  std::vector<std::string> everything;
  for (const transport::TopicInfo& topic : transport::runtimeTopics()) {
    everything.emplace_back(topic.name);
    if (topic.publisher == protocol::PublisherRole::kAgents ||
        topic.publisher == protocol::PublisherRole::kAnyone) {
      agent_topics.emplace_back(topic.name);
    }
    if (topic.publisher == protocol::PublisherRole::kWorld ||
        topic.publisher == protocol::PublisherRole::kAnyone) {
      world_topics.emplace_back(topic.name);
    }
  }
  // What each process reads (agent_node.cpp, world_node.cpp): nothing more. An agent restarted
  // after a scheduled kill (--rejoin) reads the ground truth once, for its body's position.
  const security::Grant agent{
      agent_topics,
      {trajectory, topicName<protocol::ClockTick>(), topicName<protocol::ObstacleMap>(),
       topicName<protocol::Command>(), topicName<protocol::GroundTruth>()}};
  const security::Grant world{world_topics, {trajectory}};
  const security::Grant observer{{}, everything};
  const protocol::RunLayout layout{agent_count};
  std::vector<security::Identity> identities;
  identities.reserve(layout.participantCount());
  for (uint32_t i = 0; i < layout.participantCount(); ++i) {
    const security::Grant& grant =
        i < agent_count ? agent : (i == layout.worldIndex() ? world : observer);
    identities.push_back({participantName(i, agent_count), grant});
  }
  return identities;
}

Result<transport::SecurityConfig> securityConfigFor(const security::SecurityDir& dir,
                                                    const std::string& name, uint32_t agent_count) {
  transport::SecurityConfig config;
  config.enabled = true;
  const security::IdentityFiles own = dir.identity(name);
  config.identity_ca = dir.caCertificate().string();
  config.permissions_ca = dir.caCertificate().string();
  config.governance = dir.governance().string();
  config.identity_certificate = own.certificate.string();
  config.private_key = own.private_key.string();
  config.permissions = own.permissions.string();
  const protocol::RunLayout layout{agent_count};
  for (uint32_t i = 0; i < layout.participantCount(); ++i) {
    Result<protocol::IdentityTag> tag = security::identityTagOfCertificate(
        dir.identity(participantName(i, agent_count)).certificate);
    if (!tag) {
      return Error{"security: " + tag.error().message};
    }
    config.identities.emplace_back(*tag, i);
  }
  return config;
}

uint32_t participantIndex(const scenario::Endpoint& endpoint, uint32_t agent_count) {
  const protocol::RunLayout layout{agent_count};
  switch (endpoint.kind) {
    case scenario::Endpoint::Kind::kAgent:
      return layout.agentIndex(static_cast<uint32_t>(endpoint.agent_id));
    case scenario::Endpoint::Kind::kWorld:
      return layout.worldIndex();
    case scenario::Endpoint::Kind::kRecorder:
      return layout.recorderIndex();
    case scenario::Endpoint::Kind::kAny:
      break;
  }
  return protocol::kAnyParticipant;
}

protocol::LinkParams toLinkParams(const scenario::LinkSpec& link) {
  protocol::LinkParams params;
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

void scaleLatencyToWallTime(protocol::NetworkEmulation& emulation, double real_time_factor) {
  if (!(real_time_factor > 0.0)) return;
  auto scale = [real_time_factor](protocol::LinkParams& p) {
    p.latency_mean_s /= real_time_factor;
    p.latency_jitter_s /= real_time_factor;
  };
  scale(emulation.defaults);
  for (protocol::LinkRule& rule : emulation.rules) scale(rule.params);
}

Result<protocol::NetworkEmulation> toNetworkEmulation(const scenario::NetworkSpec& network,
                                                      uint32_t agent_count) {
  protocol::NetworkEmulation emulation;
  emulation.seed = network.seed;
  emulation.defaults = toLinkParams(network.default_link);
  emulation.enabled = emulation.defaults.impaired();
  emulation.from_clock_start = network.impair_from == scenario::ImpairFrom::kClockStart;
  emulation.simulator = protocol::RunLayout{agent_count}.worldIndex();
  // Partitions first: a cut wins over any override of the same link.
  for (const scenario::PartitionSpec& partition : network.partitions) {
    // An empty group cuts nothing (in a rule it would mean everyone).
    if (partition.groups[0].empty() || partition.groups[1].empty()) continue;
    std::array<std::vector<uint32_t>, 2> sides;
    for (size_t k = 0; k < 2; ++k) {
      for (const scenario::Endpoint& e : partition.groups[k]) {
        sides[k].push_back(participantIndex(e, agent_count));
      }
      std::sort(sides[k].begin(), sides[k].end());
    }
    for (size_t k = 0; k < 2; ++k) {
      protocol::LinkRule rule;
      rule.from_group = sides[k];
      rule.to_group = sides[1 - k];
      rule.params.loss = 1.0;
      rule.params.keep_order = true;
      rule.from_s = partition.from_s;
      if (partition.until_s) rule.until_s = *partition.until_s;
      emulation.rules.push_back(std::move(rule));
    }
    emulation.enabled = true;
  }
  for (const scenario::LinkOverride& link : network.links) {
    protocol::LinkRule rule;
    rule.from = participantIndex(link.from, agent_count);
    rule.to = participantIndex(link.to, agent_count);
    rule.params = toLinkParams(link.link);
    if (link.from_s) rule.from_s = *link.from_s;
    if (link.until_s) rule.until_s = *link.until_s;
    emulation.enabled = emulation.enabled || rule.params.impaired();
    emulation.rules.push_back(rule);
  }
  if (Status s = protocol::checkNetworkEmulation(emulation); !s) {
    return Error{"network: " + s.error().message};
  }
  return emulation;
}

transport::EndpointDiscovery toEndpointDiscovery(scenario::EndpointDiscoveryMode mode,
                                                 int agent_count, bool secured) {
  return scenario::resolveEndpointDiscovery(mode, agent_count, secured) ==
                 scenario::EndpointDiscoveryMode::kStatic
             ? transport::EndpointDiscovery::kStatic
             : transport::EndpointDiscovery::kSimple;
}

}  // namespace flip::participant_setup
