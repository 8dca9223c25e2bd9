// core/participant_setup: the scenario as every process's ParticipantConfig, and its network
// section as protocol::NetworkEmulation.
#include "flip/participant_setup/participant_setup.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <random>

namespace flip::participant_setup {
namespace {

using scenario::Endpoint;

Endpoint agent(int id) { return Endpoint{Endpoint::Kind::kAgent, id}; }
Endpoint world() { return Endpoint{Endpoint::Kind::kWorld, -1}; }
Endpoint recorder() { return Endpoint{Endpoint::Kind::kRecorder, -1}; }
Endpoint any() { return Endpoint{Endpoint::Kind::kAny, -1}; }

TEST(ParticipantSetupTest, EndpointsFollowTheRunLayout) {
  EXPECT_EQ(participantIndex(agent(3), 10), 3u);
  EXPECT_EQ(participantIndex(world(), 10), 10u);
  EXPECT_EQ(participantIndex(recorder(), 10), 11u);
  EXPECT_EQ(participantIndex(any(), 10), protocol::kAnyParticipant);
}

TEST(ParticipantSetupTest, AutoEndpointDiscoveryIsStaticFromEightyAgents) {
  using Mode = scenario::EndpointDiscoveryMode;
  using transport::EndpointDiscovery;
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, 20), EndpointDiscovery::kSimple);
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, scenario::kStaticDiscoveryFromAgents - 1),
            EndpointDiscovery::kSimple);
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, scenario::kStaticDiscoveryFromAgents),
            EndpointDiscovery::kStatic);
  EXPECT_EQ(toEndpointDiscovery(Mode::kSimple, 120), EndpointDiscovery::kSimple);
  EXPECT_EQ(toEndpointDiscovery(Mode::kStatic, 2), EndpointDiscovery::kStatic);
  // A secured run is static at any size; an explicit choice still wins.
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, 4, /*secured=*/true), EndpointDiscovery::kStatic);
  EXPECT_EQ(toEndpointDiscovery(Mode::kSimple, 4, /*secured=*/true), EndpointDiscovery::kSimple);
}

TEST(ParticipantSetupTest, LinkFieldsConvertWithTheirUnits) {
  scenario::LinkSpec link;
  link.latency_ms = 100.0;
  link.jitter_ms = 20.0;
  link.loss = 0.2;
  protocol::LinkParams p = toLinkParams(link);
  EXPECT_DOUBLE_EQ(p.latency_mean_s, 0.1);
  EXPECT_DOUBLE_EQ(p.latency_jitter_s, 0.02);
  EXPECT_DOUBLE_EQ(p.loss, 0.2);
  EXPECT_EQ(p.burst_enter, 0.0);
  EXPECT_TRUE(p.keep_order);
  link.gilbert_elliott = scenario::GilbertElliottSpec{0.05, 0.25, 0.9};
  p = toLinkParams(link);
  EXPECT_DOUBLE_EQ(p.burst_enter, 0.05);
  EXPECT_DOUBLE_EQ(p.burst_exit, 0.25);
  EXPECT_DOUBLE_EQ(p.burst_loss, 0.9);
}

// Random networks: for every (sender, receiver) of the run the transport's first-match lookup
// gives the scenario's linkFor, converted.
TEST(ParticipantSetupTest, EveryLinkMatchesTheScenarioLookup) {
  std::mt19937_64 rng = flip_test::seededRng(17);
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 5;
  auto endpoint = [&]() {
    switch (kind(rng)) {
      case 0:
        return agent(static_cast<int>(rng() % n));
      case 1:
        return world();
      case 2:
        return recorder();
      default:
        return any();
    }
  };
  for (int trial = 0; trial < 30; ++trial) {
    scenario::NetworkSpec net;
    net.seed = rng();
    net.default_link.loss = 0.1 * u(rng);
    for (int k = 0; k < 6; ++k) {
      scenario::LinkOverride o{endpoint(), endpoint(), {}};
      o.link.latency_ms = 200.0 * u(rng);
      o.link.loss = u(rng);
      net.links.push_back(o);
    }
    if (trial % 2 == 0) {  // a partition over a random split of agents, world and recorder
      scenario::PartitionSpec partition;
      std::vector<Endpoint> members = {world(), recorder()};
      for (int i = 0; i < n; ++i) members.push_back(agent(i));
      for (const Endpoint& m : members) {
        const int side = static_cast<int>(rng() % 3);  // 2: in neither group
        if (side < 2) partition.groups[side].push_back(m);
      }
      partition.from_s = trial % 4 == 0 ? 0.0 : 5.0;
      if (trial % 3 == 0) partition.until_s = 10.0;
      net.partitions.push_back(partition);
    }
    const Result<protocol::NetworkEmulation> e = toNetworkEmulation(net, n);
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e->seed, net.seed);
    EXPECT_TRUE(e->enabled);
    std::vector<Endpoint> all;
    for (int i = 0; i < n; ++i) {
      all.push_back(agent(i));
    }
    all.push_back(world());
    all.push_back(recorder());
    for (const double now : {0.0, 6.0, 12.0}) {
      for (const Endpoint& from : all) {
        for (const Endpoint& to : all) {
          const protocol::LinkParams want = toLinkParams(scenario::linkFor(net, from, to, now));
          const protocol::LinkParams& got =
              e->paramsFor(participantIndex(from, n), participantIndex(to, n), now);
          EXPECT_EQ(got.latency_mean_s, want.latency_mean_s) << trial << " at " << now;
          EXPECT_EQ(got.loss, want.loss) << trial << " at " << now;
        }
      }
    }
  }
}

TEST(ParticipantSetupTest, AnUnimpairedNetworkIsDisabled) {
  scenario::Scenario s;
  const Result<protocol::NetworkEmulation> e = toNetworkEmulation(s.network, 3);
  ASSERT_TRUE(e.ok());
  EXPECT_FALSE(e->enabled);
  s.network.links.push_back({agent(1), any(), {}});
  s.network.links.back().link.latency_ms = 5.0;
  EXPECT_TRUE(toNetworkEmulation(s.network, 3)->enabled);
  EXPECT_FALSE(toNetworkEmulation(s.network, 3)->from_clock_start);
  s.network.impair_from = scenario::ImpairFrom::kClockStart;
  EXPECT_TRUE(toNetworkEmulation(s.network, 3)->from_clock_start);
}

TEST(ParticipantSetupTest, LatencyIsSimTimeSoAFasterClockHoldsDatagramsShorter) {
  scenario::Scenario s;
  s.agents.count = 4;
  s.network.default_link.latency_ms = 200.0;
  s.network.default_link.jitter_ms = 40.0;
  s.network.links.push_back({agent(1), any(), {}});
  s.network.links.back().link.latency_ms = 100.0;
  s.world.clock.real_time_factor = 4.0;
  const auto fast = participantConfigFor(s, Role::kAgent, 0, 1);
  ASSERT_TRUE(fast.ok()) << fast.error().message;
  EXPECT_DOUBLE_EQ(fast->emulation.defaults.latency_mean_s, 0.05);
  EXPECT_DOUBLE_EQ(fast->emulation.defaults.latency_jitter_s, 0.01);
  ASSERT_FALSE(fast->emulation.rules.empty());
  EXPECT_DOUBLE_EQ(fast->emulation.rules.front().params.latency_mean_s, 0.025);
  s.world.clock.lockstep = true;  // no fixed rate: wall time as given
  EXPECT_DOUBLE_EQ(participantConfigFor(s, Role::kAgent, 0, 1)->emulation.defaults.latency_mean_s,
                   0.2);
}

TEST(ParticipantSetupTest, EveryRoleGetsItsPlaceInTheRunLayout) {
  scenario::Scenario s;
  s.agents.count = 20;
  struct Row {
    Role role;
    uint32_t index;
    uint32_t participant;
    const char* name;
  };
  for (const Row& row :
       {Row{Role::kAgent, 7, 7, "flip_agent_7"}, Row{Role::kWorld, 0, 20, "flip_world"},
        Row{Role::kRecorder, 0, 21, "flip_recorder"}, Row{Role::kTool, 0, 22, "flip_tool_0"}}) {
    const auto c = participantConfigFor(s, row.role, row.index, 42);
    ASSERT_TRUE(c.ok()) << toString(row.role) << ": " << c.error().message;
    EXPECT_EQ(c->participant_index, row.participant) << toString(row.role);
    EXPECT_EQ(c->name, row.name);
    EXPECT_EQ(c->domain_id, 42u);
    EXPECT_EQ(c->participant_count, 23u);
    EXPECT_EQ(c->agent_count, 20u);
    EXPECT_TRUE(transport::checkParticipantConfig(*c).ok());
  }
}

TEST(ParticipantSetupTest, EveryProcessOfARunGetsTheSameDiscoveryAndNetwork) {
  scenario::Scenario s;
  s.agents.count = 100;
  s.network.default_link.loss = 0.2;
  s.network.seed = 77;
  const auto agent = participantConfigFor(s, Role::kAgent, 3, 1);
  const auto world = participantConfigFor(s, Role::kWorld, 0, 1);
  ASSERT_TRUE(agent.ok() && world.ok());
  EXPECT_EQ(agent->endpoint_discovery, transport::EndpointDiscovery::kStatic);  // auto at 100
  EXPECT_EQ(world->endpoint_discovery, agent->endpoint_discovery);
  EXPECT_TRUE(agent->emulation.enabled);
  EXPECT_EQ(agent->emulation.seed, 77u);
  EXPECT_DOUBLE_EQ(world->emulation.defaults.loss, 0.2);
}

TEST(ParticipantSetupTest, AnAgentOrToolOutsideTheLayoutIsAnError) {
  scenario::Scenario s;
  s.agents.count = 5;
  const auto agent = participantConfigFor(s, Role::kAgent, 5, 0);
  ASSERT_FALSE(agent.ok());
  EXPECT_EQ(agent.error().message, "agent 5: not below agents.count 5");
  EXPECT_FALSE(participantConfigFor(s, Role::kTool, 1, 0).ok());
  s.network.default_link.gilbert_elliott = scenario::GilbertElliottSpec{0.1, 0.0, 1.0};
  const auto bad_net = participantConfigFor(s, Role::kWorld, 0, 0);
  ASSERT_FALSE(bad_net.ok());
  EXPECT_EQ(bad_net.error().message.rfind("network: ", 0), 0u) << bad_net.error().message;
}

TEST(ParticipantSetupTest, ABurstThatNeverEndsIsAnErrorNamingTheNetwork) {
  scenario::NetworkSpec net;
  net.default_link.gilbert_elliott = scenario::GilbertElliottSpec{0.1, 0.0, 1.0};
  const Result<protocol::NetworkEmulation> e = toNetworkEmulation(net, 3);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message.rfind("network: ", 0), 0u) << e.error().message;
}

}  // namespace
}  // namespace flip::participant_setup
