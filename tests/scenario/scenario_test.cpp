// Scenario struct helpers: enum names, endpoint matching, per-link lookup, and the YAML writer
// (a written scenario loads back equal, also for seeded random scenarios).
#include "flip/scenario/scenario.hpp"
#include "flip/scenario/loader.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <random>

namespace flip::scenario {
namespace {

Endpoint agent(int id) { return Endpoint{Endpoint::Kind::kAgent, id}; }
const Endpoint kWorld{Endpoint::Kind::kWorld, -1};
const Endpoint kRecorder{Endpoint::Kind::kRecorder, -1};
const Endpoint kAny{Endpoint::Kind::kAny, -1};

TEST(ScenarioTest, NamesRoundTrip) {
  for (int i = 0; i <= static_cast<int>(FormationShape::kExplicit); ++i) {
    const auto shape = static_cast<FormationShape>(i);
    EXPECT_EQ(formationShapeFromString(toString(shape)), shape);
  }
  EXPECT_EQ(mapKindFromString("octomap"), MapKind::kOctomap);
  EXPECT_EQ(plannerMethodFromString("laplacian"), PlannerMethod::kLaplacian);
  for (int i = 0; i <= static_cast<int>(PlannerMethod::kLaplacianClique); ++i) {
    const auto method = static_cast<PlannerMethod>(i);
    EXPECT_EQ(plannerMethodFromString(toString(method)), method);
  }
  EXPECT_EQ(plannerMethodFromString("laplacian_sparse"), PlannerMethod::kLaplacianSparse);
  EXPECT_EQ(plannerMethodFromString("laplacian_clique"), PlannerMethod::kLaplacianClique);
  for (int i = 0; i <= static_cast<int>(EndpointDiscoveryMode::kStatic); ++i) {
    const auto mode = static_cast<EndpointDiscoveryMode>(i);
    EXPECT_EQ(endpointDiscoveryModeFromString(toString(mode)), mode);
  }
  EXPECT_FALSE(formationShapeFromString("Cube"));
}

TEST(ScenarioTest, EndpointsMatchConcreteProcesses) {
  EXPECT_TRUE(kAny.matches(agent(3)));
  EXPECT_TRUE(kAny.matches(kWorld));
  EXPECT_TRUE(agent(3).matches(agent(3)));
  EXPECT_FALSE(agent(3).matches(agent(4)));
  EXPECT_FALSE(agent(3).matches(kWorld));
  EXPECT_EQ(toString(agent(12)), "12");
  EXPECT_EQ(toString(kAny), "*");
}

TEST(ScenarioTest, LinkForUsesTheFirstMatchingOverride) {
  NetworkSpec network;
  network.default_link.latency_ms = 5.0;
  LinkSpec slow;
  slow.latency_ms = 200.0;
  LinkSpec lossy;
  lossy.loss = 0.5;
  network.links = {{agent(1), kWorld, lossy}, {agent(1), kAny, slow}};
  EXPECT_DOUBLE_EQ(linkFor(network, agent(1), agent(2)).latency_ms, 200.0);
  EXPECT_DOUBLE_EQ(linkFor(network, agent(1), kWorld).loss, 0.5);
  EXPECT_DOUBLE_EQ(linkFor(network, agent(2), agent(1)).latency_ms, 5.0);
}

TEST(ScenarioTest, TheWorldsLinksTakeOnlyOverridesNamingTheWorld) {
  NetworkSpec network;
  network.default_link.loss = 0.3;
  LinkSpec cut;
  cut.loss = 1.0;
  LinkSpec slow;
  slow.latency_ms = 200.0;
  network.links = {{agent(1), kAny, cut}, {agent(2), kWorld, slow}, {kAny, kWorld, cut}};
  EXPECT_EQ(linkFor(network, agent(1), agent(3)).loss, 1.0);
  EXPECT_EQ(linkFor(network, agent(3), kWorld).loss, 1.0);    // an entry naming the world applies
  EXPECT_EQ(linkFor(network, kWorld, agent(1)), LinkSpec{});  // a '*' entry or the default: not
  network.links.pop_back();
  EXPECT_EQ(linkFor(network, agent(1), kWorld), LinkSpec{});
  EXPECT_EQ(linkFor(network, kWorld, kRecorder), LinkSpec{});
  EXPECT_EQ(linkFor(network, agent(2), kWorld).latency_ms, 200.0);
  EXPECT_EQ(linkFor(network, agent(3), kRecorder).loss, 0.3);
}

TEST(ScenarioTest, APartitionCutsBothWaysBetweenItsGroupsInItsWindowOnly) {
  NetworkSpec network;
  network.default_link.latency_ms = 5.0;
  PartitionSpec partition;
  partition.groups[0] = {agent(0), agent(1)};
  partition.groups[1] = {agent(2), kRecorder};
  partition.from_s = 4.0;
  partition.until_s = 9.0;
  network.partitions = {partition};
  LinkSpec slow;
  slow.latency_ms = 300.0;
  network.links = {{agent(0), kAny, slow}};
  EXPECT_EQ(linkFor(network, agent(0), agent(2), 5.0).loss, 1.0);  // wins over the override
  EXPECT_EQ(linkFor(network, agent(2), agent(1), 5.0).loss, 1.0);
  EXPECT_EQ(linkFor(network, agent(1), kRecorder, 5.0).loss, 1.0);
  EXPECT_EQ(linkFor(network, agent(0), agent(1), 5.0).latency_ms, 300.0);  // same side
  EXPECT_EQ(linkFor(network, agent(1), agent(3), 5.0).latency_ms, 5.0);    // 3 in neither
  EXPECT_EQ(linkFor(network, agent(0), agent(2), 3.9).latency_ms, 300.0);  // before the window
  EXPECT_EQ(linkFor(network, agent(2), agent(1), 9.0).loss, 0.0);          // after it
}

TEST(ScenarioTest, LinkOverridesInheritTheDefaultLink) {
  const auto outcome = parseScenario(
      ParseInput{"agents: {count: 4}\n"
                 "network:\n"
                 "  default: {latency_ms: 20, loss: 0.1, gilbert_elliott: {p_good_to_bad: 0.05}}\n"
                 "  links: [{from: 2, to: '*', loss: 0.3, gilbert_elliott: {loss_in_bad: 0.5}}]\n",
                 "x.yaml",
                 "/",
                 "x",
                 {}});
  ASSERT_TRUE(outcome.scenario);
  const LinkSpec link = linkFor(outcome.scenario->network, agent(2), agent(3));
  EXPECT_DOUBLE_EQ(link.latency_ms, 20.0);
  EXPECT_DOUBLE_EQ(link.loss, 0.3);
  ASSERT_TRUE(link.gilbert_elliott);
  EXPECT_DOUBLE_EQ(link.gilbert_elliott->p_good_to_bad, 0.05);
  EXPECT_DOUBLE_EQ(link.gilbert_elliott->loss_in_bad, 0.5);
}

// A valid scenario with every optional part filled from a seeded generator.
Scenario randomScenario(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s;
  s.name = "random-" + std::to_string(rng() % 1000);
  s.seed = rng();
  s.duration_s = 50.0 + 50.0 * u(rng);
  s.agents.count = 4;
  s.agents.start_center = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
  s.agents.goal_center = s.agents.start_center + Eigen::Vector3d(30.0 * u(rng) + 5.0, u(rng), 0.0);
  s.agents.formation.shape = FormationShape::kExplicit;
  for (int i = 0; i < 4; ++i) s.agents.formation.points.emplace_back(2.0 * i + u(rng), u(rng), 0.0);
  s.world.map.forest.obstacle_count = static_cast<int>(rng() % 50);
  s.world.map.forest.radius_min_m = 0.1 + 0.1 * u(rng);
  s.world.map.octomap_file = "/tmp/a map.bt";
  s.world.clock = {0.1 + u(rng), 10.0 + 90.0 * u(rng), true};
  s.world.tracking_noise_m = 0.1 * u(rng);
  s.planner.method = static_cast<PlannerMethod>(rng() % 4);
  s.planner.overrides = {{"max_vel", 1.5 + u(rng)},
                         {"w_formation", 1e4 * u(rng)},
                         {"laplacian_weight", 1e4 * u(rng)},
                         {"laplacian_edge_fraction", 0.05 + 0.9 * u(rng)},
                         {"laplacian_clique_tolerance_m", 0.1 + u(rng)}};
  s.network.default_link = {100.0 * u(rng), 10.0 * u(rng), u(rng),
                            GilbertElliottSpec{u(rng), u(rng), u(rng)}};
  s.network.endpoint_discovery = static_cast<EndpointDiscoveryMode>(rng() % 3);
  s.network.impair_from = static_cast<ImpairFrom>(rng() % 2);
  s.network.links = {
      {agent(1), kWorld, {u(rng), 0.0, 0.2, std::nullopt}, 2.0 + u(rng), 10.0 + u(rng)},
      {kAny, Endpoint{Endpoint::Kind::kRecorder, -1}, {0.0, 1.0, 0.0, std::nullopt}}};
  FaultSpec drift{2, 5.0 * u(rng), 30.0, protocol::Fault{protocol::FaultKind::kDrift}};
  drift.fault.drift_velocity_mps = Eigen::Vector3d(u(rng), 0, 0);
  FaultSpec wander{3, 1.0, std::nullopt, protocol::Fault{protocol::FaultKind::kWander}};
  wander.fault.wander_speed_mps = 1 + u(rng);
  wander.fault.wander_radius_m = u(rng) + 0.1;
  s.faults = {drift, wander};
  FormationSpec cube;
  cube.spacing_m = 2.0 + u(rng);
  s.commands = {{10.0, Eigen::Vector3d(u(rng), 2.0, 3.0), std::nullopt},
                {20.0, std::nullopt, cube}};
  s.recorder.rate_hz = 1.0 + 20.0 * u(rng);
  return s;
}

TEST(ScenarioTest, WrittenYamlLoadsBackEqual) {
  std::mt19937_64 rng = flip_test::seededRng(2024);
  for (int trial = 0; trial < 20; ++trial) {
    const Scenario original = randomScenario(rng);
    const std::string yaml = toYaml(original);
    const auto outcome = parseScenario(ParseInput{yaml, "copy.yaml", "/elsewhere", "copy", {}});
    ASSERT_TRUE(outcome.scenario) << outcome.problems.front().toString() << "\n" << yaml;
    const Scenario& copy = *outcome.scenario;
    EXPECT_TRUE(copy.agents == original.agents) << yaml;
    EXPECT_TRUE(copy.world == original.world) << yaml;
    EXPECT_TRUE(copy.planner == original.planner) << yaml;
    EXPECT_TRUE(copy.network == original.network) << yaml;
    EXPECT_TRUE(copy.faults == original.faults) << yaml;
    EXPECT_TRUE(copy.commands == original.commands) << yaml;
    EXPECT_TRUE(copy == original) << yaml;
  }
}

TEST(ScenarioTest, WrittenDefaultsLoadBackEqual) {
  Scenario defaults;
  defaults.name = "defaults";
  const auto outcome = parseScenario(ParseInput{toYaml(defaults), "d.yaml", "/", "d", {}});
  ASSERT_TRUE(outcome.scenario) << outcome.problems.front().toString();
  EXPECT_TRUE(*outcome.scenario == defaults);
}

}  // namespace
}  // namespace flip::scenario
