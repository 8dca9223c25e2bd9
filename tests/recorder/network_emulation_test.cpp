// Scenario network section -> transport emulation: fields, endpoints and rule order follow
// docs/scenario_format.md, and a clean network leaves the emulation off.
#include "flip/recorder/network_emulation.hpp"

#include <gtest/gtest.h>

namespace flip::recorder {
namespace {

scenario::Endpoint agent(int id) {
  scenario::Endpoint e;
  e.kind = scenario::Endpoint::Kind::kAgent;
  e.agent_id = id;
  return e;
}

TEST(NetworkEmulationTest, CleanNetworkLeavesTheEmulationOff) {
  scenario::Scenario s;
  EXPECT_FALSE(networkEmulation(s).enabled);
}

TEST(NetworkEmulationTest, MapsLinkFieldsEndpointsAndRuleOrder) {
  scenario::Scenario s;
  s.agents.count = 20;
  s.network.seed = 77;
  s.network.default_link.latency_ms = 100.0;
  s.network.default_link.jitter_ms = 10.0;
  s.network.default_link.loss = 0.2;
  scenario::LinkOverride cut;
  cut.from = agent(3);
  cut.to.kind = scenario::Endpoint::Kind::kAny;
  cut.link.loss = 1.0;
  scenario::LinkOverride bursty;
  bursty.from.kind = scenario::Endpoint::Kind::kWorld;
  bursty.to.kind = scenario::Endpoint::Kind::kRecorder;
  bursty.link.gilbert_elliott = scenario::GilbertElliottSpec{0.05, 0.25, 0.9};
  s.network.links = {cut, bursty};

  const transport::NetworkEmulation e = networkEmulation(s);
  EXPECT_TRUE(e.enabled);
  EXPECT_EQ(e.seed, 77u);
  EXPECT_DOUBLE_EQ(e.defaults.latency_mean_s, 0.1);
  EXPECT_DOUBLE_EQ(e.defaults.latency_jitter_s, 0.01);
  EXPECT_DOUBLE_EQ(e.defaults.loss, 0.2);
  EXPECT_DOUBLE_EQ(e.defaults.burst_enter, 0.0);
  ASSERT_EQ(e.rules.size(), 2u);
  EXPECT_EQ(e.rules[0].from, 3u);
  EXPECT_EQ(e.rules[0].to, transport::kAnyParticipant);
  EXPECT_DOUBLE_EQ(e.rules[0].params.loss, 1.0);
  EXPECT_EQ(e.rules[1].from, 20u);  // the world is N
  EXPECT_EQ(e.rules[1].to, 21u);    // the recorder N + 1
  EXPECT_DOUBLE_EQ(e.rules[1].params.burst_enter, 0.05);
  EXPECT_DOUBLE_EQ(e.rules[1].params.burst_exit, 0.25);
  EXPECT_DOUBLE_EQ(e.rules[1].params.burst_loss, 0.9);
  EXPECT_TRUE(transport::checkNetworkEmulation(e).ok());
  // First match wins: agent 3 -> recorder is cut, the world -> recorder is bursty.
  EXPECT_DOUBLE_EQ(e.paramsFor(3, 21).loss, 1.0);
  EXPECT_DOUBLE_EQ(e.paramsFor(20, 21).burst_enter, 0.05);
  EXPECT_DOUBLE_EQ(e.paramsFor(5, 21).latency_mean_s, 0.1);
}

TEST(NetworkEmulationTest, AnImpairedOverrideAloneEnablesIt) {
  scenario::Scenario s;
  scenario::LinkOverride slow;
  slow.from = agent(0);
  slow.to = agent(1);
  slow.link.latency_ms = 50.0;
  s.network.links = {slow};
  EXPECT_TRUE(networkEmulation(s).enabled);
}

}  // namespace
}  // namespace flip::recorder
