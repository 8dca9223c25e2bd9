// The scenario's network section as transport::NetworkEmulation (core/scenario_network).
#include "flip/scenario_network/network_emulation.hpp"

#include <gtest/gtest.h>

#include <random>

namespace flip::scenario_network {
namespace {

using scenario::Endpoint;

Endpoint agent(int id) {
  return Endpoint{Endpoint::Kind::kAgent, id};
}
Endpoint world() {
  return Endpoint{Endpoint::Kind::kWorld, -1};
}
Endpoint recorder() {
  return Endpoint{Endpoint::Kind::kRecorder, -1};
}
Endpoint any() {
  return Endpoint{Endpoint::Kind::kAny, -1};
}

TEST(ScenarioNetworkTest, EndpointsFollowTheRunLayout) {
  EXPECT_EQ(participantIndex(agent(3), 10), 3u);
  EXPECT_EQ(participantIndex(world(), 10), 10u);
  EXPECT_EQ(participantIndex(recorder(), 10), 11u);
  EXPECT_EQ(participantIndex(any(), 10), transport::kAnyParticipant);
}

TEST(ScenarioNetworkTest, AutoEndpointDiscoveryIsStaticFromEightyAgents) {
  using Mode = scenario::EndpointDiscoveryMode;
  using transport::EndpointDiscovery;
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, 20), EndpointDiscovery::kSimple);
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, scenario::kStaticDiscoveryFromAgents - 1),
            EndpointDiscovery::kSimple);
  EXPECT_EQ(toEndpointDiscovery(Mode::kAuto, scenario::kStaticDiscoveryFromAgents),
            EndpointDiscovery::kStatic);
  EXPECT_EQ(toEndpointDiscovery(Mode::kSimple, 120), EndpointDiscovery::kSimple);
  EXPECT_EQ(toEndpointDiscovery(Mode::kStatic, 2), EndpointDiscovery::kStatic);
}

TEST(ScenarioNetworkTest, LinkFieldsConvertWithTheirUnits) {
  scenario::LinkSpec link;
  link.latency_ms = 100.0;
  link.jitter_ms = 20.0;
  link.loss = 0.2;
  transport::LinkParams p = toLinkParams(link);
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
TEST(ScenarioNetworkTest, EveryLinkMatchesTheScenarioLookup) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 5;
  auto endpoint = [&]() {
    switch (kind(rng)) {
      case 0: return agent(static_cast<int>(rng() % n));
      case 1: return world();
      case 2: return recorder();
      default: return any();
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
    const Result<transport::NetworkEmulation> e = toNetworkEmulation(net, n);
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e->seed, net.seed);
    EXPECT_TRUE(e->enabled);
    std::vector<Endpoint> all;
    for (int i = 0; i < n; ++i) {
      all.push_back(agent(i));
    }
    all.push_back(world());
    all.push_back(recorder());
    for (const Endpoint& from : all) {
      for (const Endpoint& to : all) {
        const transport::LinkParams want = toLinkParams(scenario::linkFor(net, from, to));
        const transport::LinkParams& got =
            e->paramsFor(participantIndex(from, n), participantIndex(to, n));
        EXPECT_EQ(got.latency_mean_s, want.latency_mean_s);
        EXPECT_EQ(got.loss, want.loss);
      }
    }
  }
}

TEST(ScenarioNetworkTest, AnUnimpairedNetworkIsDisabled) {
  scenario::Scenario s;
  const Result<transport::NetworkEmulation> e = networkEmulationFor(s);
  ASSERT_TRUE(e.ok());
  EXPECT_FALSE(e->enabled);
  s.network.links.push_back({agent(1), any(), {}});
  s.network.links.back().link.latency_ms = 5.0;
  EXPECT_TRUE(networkEmulationFor(s)->enabled);
}

TEST(ScenarioNetworkTest, ABurstThatNeverEndsIsAnErrorNamingTheNetwork) {
  scenario::NetworkSpec net;
  net.default_link.gilbert_elliott = scenario::GilbertElliottSpec{0.1, 0.0, 1.0};
  const Result<transport::NetworkEmulation> e = toNetworkEmulation(net, 3);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message.rfind("network: ", 0), 0u) << e.error().message;
}

}  // namespace
}  // namespace flip::scenario_network
