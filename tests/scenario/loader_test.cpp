// Scenario loader: valid files load, every kind of problem is reported as "source: field: reason",
// all problems are listed at once, unknown keys are caught, and --set overrides apply or fail.
#include "flip/scenario/loader.hpp"
#include "flip/scenario/planner_params.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <fstream>

namespace flip::scenario {
namespace {

std::vector<Override> overrides(const std::vector<std::string>& args) {
  std::vector<Override> out;
  for (const auto& a : args) {
    auto o = parseOverride(a);
    EXPECT_TRUE(o.ok()) << a;
    if (o) out.push_back(*o);
  }
  return out;
}

ParseOutcome parse(const std::string& text, const std::vector<std::string>& sets = {}) {
  return parseScenario(ParseInput{text, "x.yaml", "/base", "x", overrides(sets)});
}

std::vector<std::string> messages(const ParseOutcome& outcome) {
  std::vector<std::string> out;
  for (const auto& p : outcome.problems) out.push_back(p.toString());
  return out;
}

bool contains(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

::testing::AssertionResult hasProblem(const ParseOutcome& outcome, const std::string& line) {
  const auto lines = messages(outcome);
  if (contains(lines, line)) return ::testing::AssertionSuccess();
  std::string all;
  for (const auto& l : lines) all += "\n  " + l;
  return ::testing::AssertionFailure() << "missing '" << line << "'; got:" << all;
}

constexpr const char* kMinimal = "agents: {count: 4}\n";

TEST(LoaderTest, LoadsEveryShippedScenario) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(FLIP_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    const auto scenario = loadScenario(entry.path());
    ASSERT_TRUE(scenario.ok()) << scenario.error().message;
    EXPECT_EQ(scenario->name, entry.path().stem().string());
    ++loaded;
  }
  EXPECT_GE(loaded, 7);
}

TEST(LoaderTest, ShippedSmokeScenariosMatchTheirDescription) {
  const std::filesystem::path dir(FLIP_SCENARIO_DIR);
  const auto smoke = loadScenario(dir / "smoke20.yaml");
  const auto lossy = loadScenario(dir / "smoke20_lossy.yaml");
  const auto faults = loadScenario(dir / "faults20.yaml");
  ASSERT_TRUE(smoke.ok() && lossy.ok() && faults.ok());
  EXPECT_EQ(smoke->agents.count, 20);
  EXPECT_EQ(smoke->agents.formation.shape, FormationShape::kCube);
  EXPECT_EQ(smoke->world.map.kind, MapKind::kForest);
  const double distance = (smoke->agents.goal_center - smoke->agents.start_center).norm();
  EXPECT_NEAR(distance, 30.0, 3.0);
  EXPECT_EQ(lossy->agents, smoke->agents);
  EXPECT_EQ(lossy->world, smoke->world);
  EXPECT_DOUBLE_EQ(lossy->network.default_link.loss, 0.2);
  EXPECT_DOUBLE_EQ(lossy->network.default_link.latency_ms, 100.0);
  EXPECT_TRUE(lossy->network.links.empty());
  ASSERT_EQ(faults->faults.size(), 3u);
  EXPECT_EQ(faults->faults[0].fault.kind, protocol::FaultKind::kHover);
  EXPECT_EQ(faults->faults[1].fault.kind, protocol::FaultKind::kWander);
  EXPECT_EQ(faults->faults[2].fault.kind, protocol::FaultKind::kDrift);
  EXPECT_NE(faults->faults[0].agent, faults->faults[1].agent);
  EXPECT_NE(faults->faults[1].agent, faults->faults[2].agent);
  for (int n : {40, 60, 80, 100}) {
    const auto cube = loadScenario(dir / ("cube" + std::to_string(n) + ".yaml"));
    ASSERT_TRUE(cube.ok()) << cube.error().message;
    EXPECT_EQ(cube->agents.count, n);
  }
}

TEST(LoaderTest, FillsDefaultsAndInheritsTheScenarioSeed) {
  const auto outcome = parse("seed: 77\nagents: {count: 4}\n");
  ASSERT_TRUE(outcome.scenario) << messages(outcome).front();
  const Scenario& s = *outcome.scenario;
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.agents.count, 4);
  EXPECT_EQ(s.world.map.forest.seed, 77u);
  EXPECT_EQ(s.network.seed, 77u);
  EXPECT_EQ(s.agents.formation.seed, 77u);
  EXPECT_EQ(s.world.clock, ClockSpec{});
}

TEST(LoaderTest, ReportsFileFieldAndReason) {
  EXPECT_TRUE(hasProblem(parse("agents: {count: -3}\n"),
                         "x.yaml: agents.count: expected an integer in [1, 1000], got -3"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 2.5}\n"),
                         "x.yaml: agents.count: expected an integer in [1, 1000], got 2.5"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: many}\n"),
                         "x.yaml: agents.count: expected an integer in [1, 1000], got 'many'"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 4, start_center: [1, 2]}\n"),
                         "x.yaml: agents.start_center: expected 3 numbers [x, y, z], got a "
                         "sequence of 2 items"));
  EXPECT_TRUE(hasProblem(parse("world: {clock: {lockstep: maybe}}\n"),
                         "x.yaml: world.clock.lockstep: expected true or false, got 'maybe'"));
  EXPECT_TRUE(hasProblem(parse("network: {default: {loss: 1.5}}\n"),
                         "x.yaml: network.default.loss: expected a number in [0, 1], got 1.5"));
  EXPECT_TRUE(hasProblem(parse("duration_s: .nan\n"),
                         "x.yaml: duration_s: expected a number in (0, 1000000], got '.nan'"));
  EXPECT_TRUE(hasProblem(parse("agents: [1, 2]\n"),
                         "x.yaml: agents: expected a map of keys, got a sequence of 2 items"));
}

TEST(LoaderTest, ListsEveryProblemAtOnce) {
  const auto outcome = parse(
      "agents: {count: 0, radius_m: -1}\n"
      "world: {clock: {tick_hz: 0}}\n"
      "faults: [{agent: 1, type: teleport, at_s: 1}]\n"
      "recorder: {rate_hz: fast}\n");
  EXPECT_FALSE(outcome.scenario);
  EXPECT_EQ(outcome.problems.size(), 5u);
  EXPECT_TRUE(hasProblem(outcome, "x.yaml: agents.count: expected an integer in [1, 1000], got 0"));
  EXPECT_TRUE(hasProblem(outcome, "x.yaml: agents.radius_m: expected a number in (0, 5], got -1"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: world.clock.tick_hz: expected a number in (0, 1000], "
                         "got 0"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[0].type: expected one of hover, drift, wander, "
                         "ignore_formation, silent, crash, kill or late_join, got 'teleport'"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: recorder.rate_hz: expected a number in (0, 1000], got "
                         "'fast'"));
}

TEST(LoaderTest, RejectsUnknownKeysWithASuggestion) {
  const auto outcome = parse(
      "nmae: demo\n"
      "agents: {cout: 3, formation: {shape: cube, spacnig_m: 2}}\n"
      "planner: {max_velocity: 2, w_formaton: 3, zzz: 1}\n"
      "network: {links: [{from: 1, to: '*', lossy: 0.1}]}\n");
  EXPECT_TRUE(hasProblem(outcome, "x.yaml: nmae: unknown key (did you mean 'name'?)"));
  EXPECT_TRUE(hasProblem(outcome, "x.yaml: agents.cout: unknown key (did you mean 'count'?)"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: agents.formation.spacnig_m: unknown key (did you mean "
                         "'spacing_m'?)"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: planner.w_formaton: unknown key (did you mean "
                         "'w_formation'?)"));
  EXPECT_TRUE(hasProblem(outcome, "x.yaml: planner.zzz: unknown key"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: network.links[0].lossy: unknown key (did you mean "
                         "'loss'?)"));
  EXPECT_EQ(outcome.problems.size(), 7u) << "max_velocity is unknown too";
}

TEST(LoaderTest, ChecksPlannerValuesWithThePlannersOwnRules) {
  const auto outcome = parse("planner: {max_vel: -1, max_pieces: 2.5, method: laplacian}\n");
  EXPECT_TRUE(hasProblem(outcome, "x.yaml: planner.max_vel: must be a finite number > 0, got -1"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: planner.max_pieces: must be a whole number, got "
                         "2.500000"));
  const auto fine = parse("planner: {max_vel: 2.5, max_pieces: 6, replan_period_s: 0.4}\n");
  ASSERT_TRUE(fine.scenario) << messages(fine).front();
  EXPECT_EQ(fine.scenario->planner.overrides.size(), 3u);
  EXPECT_DOUBLE_EQ(fine.scenario->planner.overrides.at("replan_period_s"), 0.4);
  EXPECT_TRUE(fine.scenario->planner.method == PlannerMethod::kFlip);
}

TEST(LoaderTest, ReadsTheBaselineMethodsAndTheirSettings) {
  const auto sparse = parse(
      "planner: {method: laplacian_sparse, laplacian_weight: 500, laplacian_edge_fraction: 0.4}\n");
  ASSERT_TRUE(sparse.scenario) << messages(sparse).front();
  EXPECT_TRUE(sparse.scenario->planner.method == PlannerMethod::kLaplacianSparse);
  EXPECT_DOUBLE_EQ(sparse.scenario->planner.overrides.at("laplacian_edge_fraction"), 0.4);
  const auto clique = parse(
      kMinimal, {"planner.method=laplacian_clique", "planner.laplacian_clique_tolerance_m=0.5"});
  ASSERT_TRUE(clique.scenario) << messages(clique).front();
  EXPECT_TRUE(clique.scenario->planner.method == PlannerMethod::kLaplacianClique);
  const auto params = plannerParamsFor(*clique.scenario);
  ASSERT_TRUE(params) << params.error().message;
  EXPECT_EQ(params->formation_method, planning::FormationMethod::kLaplacianClique);
  EXPECT_DOUBLE_EQ(params->laplacian.consistency.tolerance_m, 0.5);
  EXPECT_TRUE(hasProblem(parse("planner: {laplacian_edge_fraction: 0}\n"),
                         "x.yaml: planner.laplacian_edge_fraction: must be in (0, 1], got 0"));
  EXPECT_TRUE(hasProblem(parse("planner: {laplacian_weight: -3}\n"),
                         "x.yaml: planner.laplacian_weight: must be a finite number >= 0, got -3"));
  EXPECT_TRUE(hasProblem(parse("planner: {method: laplacian_spares}\n"),
                         "x.yaml: planner.method: expected one of flip, laplacian, "
                         "laplacian_sparse or laplacian_clique, got 'laplacian_spares' (did you "
                         "mean 'laplacian_sparse'?)"));
}

TEST(LoaderTest, SuggestsTheClosestChoiceForABadName) {
  EXPECT_TRUE(hasProblem(parse("agents: {formation: {shape: hart}}\n"),
                         "x.yaml: agents.formation.shape: expected one of cube, heart, cone, "
                         "random, rectangle, rocket or explicit, got 'hart' (did you mean "
                         "'heart'?)"));
}

TEST(LoaderTest, ReadsTheEndpointDiscoveryMode) {
  const auto fallback = parse(kMinimal);
  ASSERT_TRUE(fallback.scenario);
  EXPECT_EQ(fallback.scenario->network.endpoint_discovery, EndpointDiscoveryMode::kAuto);
  const auto fixed = parse(kMinimal, {"network.endpoint_discovery=static"});
  ASSERT_TRUE(fixed.scenario) << messages(fixed).front();
  EXPECT_EQ(fixed.scenario->network.endpoint_discovery, EndpointDiscoveryMode::kStatic);
  EXPECT_TRUE(hasProblem(parse("agents: {count: 4}\nnetwork: {endpoint_discovery: statik}\n"),
                         "x.yaml: network.endpoint_discovery: expected one of auto, simple or "
                         "static, got 'statik' (did you mean 'static'?)"));
}

TEST(LoaderTest, ReadsTheClockSampleRate) {
  const auto fallback = parse(kMinimal);
  ASSERT_TRUE(fallback.scenario);
  const ClockSpec& d = fallback.scenario->world.clock;
  EXPECT_EQ(d.ticksPerClockSample(), 5);  // 50 Hz ticks, 10 samples per sim s
  EXPECT_DOUBLE_EQ(d.clockSampleInterval(), 0.1);
  const auto every = parse(kMinimal, {"world.clock.broadcast_hz=25", "world.clock.tick_hz=25"});
  ASSERT_TRUE(every.scenario) << messages(every).front();
  EXPECT_EQ(every.scenario->world.clock.ticksPerClockSample(), 1);
  const auto faster = parse(kMinimal, {"world.clock.broadcast_hz=100"});  // never above ticks
  ASSERT_TRUE(faster.scenario);
  EXPECT_EQ(faster.scenario->world.clock.ticksPerClockSample(), 1);
  const auto uneven = parse(kMinimal, {"world.clock.broadcast_hz=8", "world.clock.tick_hz=25"});
  ASSERT_TRUE(uneven.scenario);
  EXPECT_EQ(uneven.scenario->world.clock.ticksPerClockSample(), 3);  // round(25 / 8)
  EXPECT_DOUBLE_EQ(uneven.scenario->world.clock.clockSampleInterval(), 0.12);
  const auto lockstep = parse(kMinimal, {"world.clock.lockstep=true"});
  ASSERT_TRUE(lockstep.scenario);
  EXPECT_EQ(lockstep.scenario->world.clock.ticksPerClockSample(), 1);  // agents wait per tick
  EXPECT_TRUE(hasProblem(parse(kMinimal, {"world.clock.broadcast_hz=0"}),
                         "--set world.clock.broadcast_hz=0: world.clock.broadcast_hz: expected a "
                         "number in (0, 1000], got 0"));
}

TEST(LoaderTest, ReadsTheHostsOfARunAcrossHostsAndWritesThemBack) {
  const auto one = parse(kMinimal);
  ASSERT_TRUE(one.scenario);
  EXPECT_TRUE(one.scenario->network.hosts.empty());
  const auto three = parse(kMinimal, {"network.hosts=[10.0.0.1, 10.0.0.2, 10.0.0.3]"});
  ASSERT_TRUE(three.scenario) << messages(three).front();
  EXPECT_EQ(three.scenario->network.hosts,
            (std::vector<std::string>{"10.0.0.1", "10.0.0.2", "10.0.0.3"}));
  const auto again = parseScenario(ParseInput{toYaml(*three.scenario), "copy.yaml", "/", "x", {}});
  ASSERT_TRUE(again.scenario) << messages(again).front();
  EXPECT_EQ(again.scenario->network.hosts, three.scenario->network.hosts);
}

TEST(LoaderTest, ChecksTheHostsOfARunAcrossHosts) {
  const auto bad = parse("agents: {count: 4}\nnetwork: {hosts: [10.0.0.1, node2, 10.0.0.1]}\n");
  EXPECT_TRUE(hasProblem(bad,
                         "x.yaml: network.hosts[1]: expected a dotted IPv4 address such as "
                         "10.0.0.2, got 'node2'"));
  EXPECT_TRUE(hasProblem(bad,
                         "x.yaml: network.hosts[2]: '10.0.0.1' is listed twice (one entry "
                         "per host)"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 2}\nnetwork: {hosts: [10.0.0.1, 10.0.0.2, "
                               "10.0.0.3]}\n"),
                         "x.yaml: network.hosts: 3 hosts for 2 agents (agents.count): every host "
                         "flies at least one agent"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 4}\nsecurity: true\n"
                               "network: {hosts: [10.0.0.1, 10.0.0.2]}\n"),
                         "x.yaml: network.hosts: a secured run (security: true) cannot span hosts "
                         "yet: each host's launcher would make its own certificate authority"));
  // Agents 0 and 1 fly on the first host, 2 and 3 on the second.
  const std::string kills =
      "agents: {count: 4}\nduration_s: 20\nnetwork: {hosts: [10.0.0.1, 10.0.0.2]}\n"
      "faults:\n  - {type: kill, agent: 1, at_s: 5}\n  - {type: kill, agent: 3, at_s: 5}\n";
  const auto killed = parse(kills);
  EXPECT_EQ(killed.problems.size(), 1u) << ::testing::PrintToString(messages(killed));
  EXPECT_TRUE(hasProblem(killed,
                         "x.yaml: faults (kill of agent 3 at 5 s).agent: agent 3 flies on "
                         "host 2 of 2: process faults need the agent on the first host "
                         "(agents 0..1), whose launcher sees the clock"));
}

TEST(LoaderTest, ReadsWhenTheImpairmentsStart) {
  const auto fallback = parse(kMinimal);
  ASSERT_TRUE(fallback.scenario);
  EXPECT_EQ(fallback.scenario->network.impair_from, ImpairFrom::kDiscovery);
  const auto late = parse(kMinimal, {"network.impair_from=clock_start"});
  ASSERT_TRUE(late.scenario) << messages(late).front();
  EXPECT_EQ(late.scenario->network.impair_from, ImpairFrom::kClockStart);
  EXPECT_TRUE(hasProblem(parse("agents: {count: 4}\nnetwork: {impair_from: start}\n"),
                         "x.yaml: network.impair_from: expected one of discovery or clock_start, "
                         "got 'start'"));
}

TEST(LoaderTest, ReadsTheSimTimeWindowOfALinkOverride) {
  const auto windowed = parse(
      "agents: {count: 8}\nnetwork:\n  links:\n"
      "    - {from: 4, to: '*', loss: 1, from_s: 8, until_s: 14}\n    - {from: 2, to: 3, loss: "
      "0.5}\n");
  ASSERT_TRUE(windowed.scenario) << messages(windowed).front();
  const auto& links = windowed.scenario->network.links;
  ASSERT_EQ(links.size(), 2u);
  EXPECT_EQ(links[0].from_s, 8.0);
  EXPECT_EQ(links[0].until_s, 14.0);
  EXPECT_FALSE(links[1].from_s || links[1].until_s);
  const Endpoint agent4{Endpoint::Kind::kAgent, 4};
  const Endpoint agent5{Endpoint::Kind::kAgent, 5};
  EXPECT_EQ(linkFor(windowed.scenario->network, agent4, agent5, 7.9).loss, 0.0);
  EXPECT_EQ(linkFor(windowed.scenario->network, agent4, agent5, 8.0).loss, 1.0);
  EXPECT_EQ(linkFor(windowed.scenario->network, agent4, agent5, 14.0).loss, 0.0);
  EXPECT_TRUE(hasProblem(
      parse("agents: {count: 8}\nnetwork: {links: [{from: 4, to: '*', from_s: 9, until_s: 3}]}\n"),
      "x.yaml: network.links[0].until_s: expected a time after from_s (9), got 3"));
  EXPECT_TRUE(
      hasProblem(parse("agents: {count: 8}\nnetwork: {links: [{from: 4, to: '*', until_s: -1}]}\n"),
                 "x.yaml: network.links[0].until_s: expected a number >= 0, got -1"));
}

TEST(LoaderTest, ReportsSyntaxErrorsAndDuplicateKeys) {
  const auto syntax = parse("agents:\n  count: [1, 2\n");
  ASSERT_EQ(syntax.problems.size(), 1u);
  EXPECT_EQ(syntax.problems[0].source, "x.yaml");
  EXPECT_EQ(syntax.problems[0].reason.rfind("line ", 0), 0u) << syntax.problems[0].reason;
  EXPECT_TRUE(hasProblem(parse("agents: {count: 3}\nagents: {count: 4}\n"),
                         "x.yaml: agents: duplicate key"));
  EXPECT_TRUE(hasProblem(parse(""), "x.yaml: the file is empty; see docs/scenario_format.md"));
}

TEST(LoaderTest, RequiresFaultAndCommandFields) {
  const auto outcome = parse(
      "faults: [{type: drift, at_s: 1}]\n"
      "commands: [{at_s: 3}, {goal_center: [1, 2, 3]}]\n");
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[0].agent: required (the abnormal agent's id; or process: "
                         "world or recorder)"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[0].params.velocity_mps: required ([vx, vy, vz] "
                         "in m/s for a drift fault)"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: commands[0].goal_center: a command needs goal_center, "
                         "formation or both"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: commands[1].at_s: required (sim time of the command, "
                         "seconds)"));
}

TEST(LoaderTest, ChecksAcrossFields) {
  const auto outcome = parse(
      "duration_s: 30\n"
      "agents: {count: 5, start_center: [0, 0, 2], goal_center: [0, 0.1, 2]}\n"
      "faults:\n"
      "  - {agent: 5, type: hover, at_s: 1}\n"
      "  - {agent: 2, type: hover, at_s: 8, until_s: 4}\n"
      "  - {agent: 3, type: crash, at_s: 40}\n"
      "  - {agent: 1, type: hover, at_s: 1, until_s: 10}\n"
      "  - {agent: 1, type: silent, at_s: 5}\n"
      "network: {links: [{from: 9, to: world}]}\n"
      "commands: [{at_s: 31, goal_center: [5, 5, 5]}]\n");
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: agents.goal_center: is 0.1 m from agents.start_center; "
                         "the goal must differ from the start by more than 2 * "
                         "agents.radius_m"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[0].agent: agent 5 does not exist (agents.count "
                         "is 5)"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[1].until_s: expected a time after at_s (8), got "
                         "4"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[2].at_s: expected a time before the end of the "
                         "run (duration_s 30), got 40"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: faults[4]: overlaps faults[3] for agent 1; an agent "
                         "has one fault at a time"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: network.links[0].from: agent 9 does not exist "
                         "(agents.count is 5)"));
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: commands[0].at_s: expected a time before the end of "
                         "the run (duration_s 30), got 31"));
  EXPECT_EQ(outcome.problems.size(), 7u);
}

TEST(LoaderTest, ADensityOverAHugeRegionHitsTheObstacleCapInsteadOfOverflowing) {
  EXPECT_TRUE(hasProblem(
      parse("world: {map: {forest: {region_min: [0, 0, 0], region_max: [1e100, 1e100, 6], "
            "density_per_m2: 1}}}\n"),
      "x.yaml: world.map.forest.density_per_m2: gives 1e+200 obstacles over the region's "
      "1e+200 m^2, above the cap of 100000"))
      << messages(parse("world: {map: {forest: {region_min: [0, 0, 0], region_max: [1e100, "
                        "1e100, 6], density_per_m2: 1}}}\n"))
             .front();
  const auto fine = parse(
      "world: {map: {forest: {region_min: [0, 0, 0], region_max: [10, 20, 6], "
      "density_per_m2: 0.05}}}\n");
  ASSERT_TRUE(fine.scenario);
  EXPECT_EQ(fine.scenario->world.map.forest.obstacle_count, 10);
}

TEST(LoaderTest, AYamlTextThatMakesTheParserAllocateWithoutEndIsAProblemNotACrash) {
  // yaml-cpp 0.7 allocates until the machine runs out on these (found by loader_fuzz_test).
  for (const char* text : {",", " , 9"}) {
    const auto outcome = parse(text);
    EXPECT_FALSE(outcome.scenario);
    ASSERT_EQ(outcome.problems.size(), 1u) << text;
    EXPECT_NE(outcome.problems[0].reason.find("memory budget"), std::string::npos)
        << outcome.problems[0].toString();
  }
  // --set values are parsed under the same budget (yaml-cpp reads a lone ',' as nothing there).
  EXPECT_TRUE(hasProblem(parse("seed: 3\n", {"seed=,"}),
                         "--set seed=,: seed: expected a value "
                         "after '='"));
  EXPECT_TRUE(parse("seed: 3\n").scenario);  // the budget is lifted afterwards
}

TEST(LoaderTest, ListsAndStringsHaveBounds) {
  std::string faults = "faults:\n";
  for (int i = 0; i < 1025; ++i) faults += "  - {agent: 0, type: hover, at_s: 1}\n";
  EXPECT_TRUE(hasProblem(parse(faults),
                         "x.yaml: faults: expected at most 1024 {agent, type, at_s} faults, got "
                         "1025"));
  std::string commands = "commands:\n";
  for (int i = 0; i < 49; ++i) commands += "  - {at_s: 1, goal_center: [1, 2, 3]}\n";
  EXPECT_TRUE(hasProblem(parse(commands),
                         "x.yaml: commands: expected at most 48 {at_s, goal_center, formation} "
                         "commands, got 49"));
  std::string points = "agents: {formation: {shape: explicit, points: [";
  for (int i = 0; i < 1001; ++i) points += std::string(i > 0 ? ", " : "") + "[0, 0, 0]";
  EXPECT_TRUE(hasProblem(parse(points + "]}}\n"),
                         "x.yaml: agents.formation.points: expected at most 1000 points (one per "
                         "agent), got 1001"));
  EXPECT_TRUE(hasProblem(parse("name: " + std::string(5000, 'a') + "\n"),
                         "x.yaml: name: expected at most 4096 characters, got 5000"));
}

TEST(LoaderTest, ReadsPartitionsWithRangesAndChecksThem) {
  const auto outcome = parse(
      "duration_s: 30\n"
      "agents: {count: 6}\n"
      "network:\n"
      "  partitions:\n"
      "    - {groups: [['0-2', world], [3, '4-5']], from_s: 8, until_s: 13}\n");
  ASSERT_TRUE(outcome.scenario) << messages(outcome).front();
  const auto& partitions = outcome.scenario->network.partitions;
  ASSERT_EQ(partitions.size(), 1u);
  const std::vector<Endpoint> a = {{Endpoint::Kind::kAgent, 0},
                                   {Endpoint::Kind::kAgent, 1},
                                   {Endpoint::Kind::kAgent, 2},
                                   {Endpoint::Kind::kWorld, -1}};
  EXPECT_EQ(partitions[0].groups[0], a);
  EXPECT_EQ(partitions[0].groups[1].size(), 3u);
  EXPECT_DOUBLE_EQ(partitions[0].from_s, 8.0);
  EXPECT_EQ(partitions[0].until_s, std::optional<double>(13.0));
  const auto again =
      parseScenario(ParseInput{toYaml(*outcome.scenario), "copy.yaml", "/", "x", {}});
  ASSERT_TRUE(again.scenario);
  EXPECT_EQ(again.scenario->network.partitions, partitions);

  const std::vector<std::string> bad =
      messages(parse("agents: {count: 6}\n"
                     "network:\n"
                     "  partitions:\n"
                     "    - {groups: [['0-2'], ['2-9']], from_s: 8, until_s: 4}\n"
                     "    - {groups: [['5-1', '*'], []]}\n"
                     "    - {groups: [[1]]}\n"));
  EXPECT_TRUE(contains(bad,
                       "x.yaml: network.partitions[1].groups[0][0]: expected an agent id, "
                       "an 'a-b' id range (a <= b < 1000), world or recorder, got '5-1'"))
      << ::testing::PrintToString(bad);
  EXPECT_TRUE(contains(bad,
                       "x.yaml: network.partitions[1].groups[0][1]: '*' is not a group "
                       "member; list the agents"));
  EXPECT_TRUE(contains(bad,
                       "x.yaml: network.partitions[1].groups[1]: expected a non-empty list "
                       "of agent ids, 'a-b' id ranges, world or recorder, got a sequence "
                       "of 0 items"))
      << ::testing::PrintToString(bad);
  EXPECT_TRUE(contains(bad,
                       "x.yaml: network.partitions[2].groups: expected two groups, got a "
                       "sequence of 1 item"))
      << ::testing::PrintToString(bad);
  EXPECT_EQ(bad.size(), 4u) << ::testing::PrintToString(bad);
  const std::vector<std::string> cross = messages(
      parse("agents: {count: 6}\n"
            "network: {partitions: [{groups: [['0-2'], ['2-9']], from_s: 8, until_s: 4}]}\n"));
  EXPECT_TRUE(contains(cross,
                       "x.yaml: network.partitions[0].groups[1]: agent 6 does not exist "
                       "(agents.count is 6)"))
      << ::testing::PrintToString(cross);
  EXPECT_TRUE(contains(cross, "x.yaml: network.partitions[0].groups: 2 is in both groups"));
  EXPECT_TRUE(contains(cross,
                       "x.yaml: network.partitions[0].until_s: expected a time after "
                       "from_s (8), got 4"));
}

TEST(LoaderTest, ReadsKillsRestartsAndLateJoinsAsProcessFaults) {
  const auto outcome = parse(
      "duration_s: 30\n"
      "agents: {count: 5}\n"
      "faults:\n"
      "  - {agent: 1, type: hover, at_s: 2, until_s: 4}\n"
      "  - {agent: 1, type: kill, at_s: 8, until_s: 12}\n"
      "  - {agent: 2, type: kill, at_s: 9}\n"
      "  - {agent: 4, type: late_join, at_s: 5}\n"
      "  - {agent: 0, type: kill, at_s: 3, params: {body: fall}}\n"
      "  - {agent: 3, type: kill, at_s: 20, until_s: 25, params: {body: hover}}\n");
  ASSERT_TRUE(outcome.scenario) << messages(outcome).front();
  const Scenario& s = *outcome.scenario;
  ASSERT_EQ(s.faults.size(), 1u);
  ASSERT_EQ(s.process_faults.size(), 5u);
  EXPECT_EQ(s.process_faults[0].body, KilledBody::kCoast);
  EXPECT_EQ(s.process_faults[3].body, KilledBody::kFall);
  EXPECT_EQ(s.process_faults[4].body, KilledBody::kHover);
  EXPECT_EQ(s.faults[0].fault.kind, protocol::FaultKind::kHover);
  EXPECT_EQ(s.process_faults[0],
            (ProcessFaultSpec{1, ProcessFaultKind::kKill, 8.0, std::optional<double>(12.0)}));
  EXPECT_EQ(s.process_faults[1], (ProcessFaultSpec{2, ProcessFaultKind::kKill, 9.0, {}}));
  EXPECT_EQ(s.process_faults[2], (ProcessFaultSpec{4, ProcessFaultKind::kLateJoin, 5.0, {}}));
  EXPECT_DOUBLE_EQ(s.process_faults[2].absentFrom(), 0.0);
  EXPECT_DOUBLE_EQ(s.process_faults[2].absentUntil(), 5.0);
  EXPECT_DOUBLE_EQ(s.process_faults[0].absentUntil(), 12.0);
  // The copy the launcher writes for its children reads back the same.
  const auto again = parseScenario(ParseInput{toYaml(s), "copy.yaml", "/", "x", {}});
  ASSERT_TRUE(again.scenario);
  EXPECT_EQ(again.scenario->process_faults, s.process_faults);
  EXPECT_EQ(again.scenario->faults, s.faults);
}

TEST(LoaderTest, ChecksProcessFaults) {
  // Four entries every parse below shares: indices 0-3.
  const std::string head =
      "duration_s: 30\n"
      "agents: {count: 3}\n"
      "faults:\n"
      "  - {agent: 7, type: kill, at_s: 1}\n"
      "  - {agent: 0, type: kill, at_s: 8, until_s: 6}\n"
      "  - {agent: 1, type: kill, at_s: 8, until_s: 40}\n"
      "  - {agent: 2, type: late_join, at_s: 0}\n";
  const std::string kill_at_10 = "  - {agent: 1, type: kill, at_s: 10}\n";
  const auto outcome =
      parse(head + "  - {agent: 2, type: late_join, at_s: 4, until_s: 9}\n" + kill_at_10 +
            "  - {agent: 0, type: kill, at_s: 1, params: {body: glide}}\n");
  const std::vector<std::string> m = messages(outcome);
  EXPECT_TRUE(contains(m,
                       "x.yaml: faults[4].until_s: a late_join has no end (it starts the "
                       "agent at at_s)"));
  EXPECT_TRUE(contains(m,
                       "x.yaml: faults[6].params.body: expected one of coast, hover or fall, got "
                       "'glide'"))
      << ::testing::PrintToString(m);
  EXPECT_EQ(m.size(), 2u) << ::testing::PrintToString(m);
  // Once the fields read cleanly, the cross-field checks speak.
  const auto cross = parse(head + kill_at_10);
  const std::vector<std::string> c = messages(cross);
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of agent 7 at 1 s).agent: agent 7 does not "
                       "exist (agents.count is 3)"))
      << ::testing::PrintToString(c);
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of agent 0 at 8 s).until_s: expected a time "
                       "after at_s (8), got 6"));
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of agent 1 at 8 s).until_s: expected a time "
                       "before the end of the run (duration_s 30), got 40"));
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (late_join of agent 2 at 0 s).at_s: a late join needs "
                       "at_s > 0"));
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of agent 1 at 10 s): overlaps the kill at 8 s of "
                       "the same agent; an agent's process is absent once at a time"));
  EXPECT_EQ(c.size(), 5u) << ::testing::PrintToString(c);
  EXPECT_TRUE(hasProblem(parse("faults: [{agent: 0, type: kill, at_s: 1, until_s: 4, "
                               "params: {body: fall}}]\n"),
                         "x.yaml: faults (kill of agent 0 at 1 s).until_s: a body that fell does "
                         "not fly again: restart a coast or hover"));
  EXPECT_TRUE(hasProblem(parse("faults: [{agent: 0, type: late_join, at_s: 1, "
                               "params: {body: hover}}]\n"),
                         "x.yaml: faults[0].params: unknown key"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 2}\n"
                               "faults: [{agent: 0, type: late_join, at_s: 1},\n"
                               "         {agent: 1, type: late_join, at_s: 2}]\n"),
                         "x.yaml: faults: every agent joins late; at least one must fly from "
                         "the start"));
}

TEST(LoaderTest, ReadsRecorderKillsAsServiceFaults) {
  const auto outcome = parse(
      "duration_s: 30\n"
      "agents: {count: 5}\n"
      "faults:\n"
      "  - {agent: 1, type: kill, at_s: 8, until_s: 12}\n"
      "  - {process: recorder, type: kill, at_s: 6, until_s: 9}\n"
      "  - {process: world, type: kill, at_s: 14, until_s: 16}\n");
  ASSERT_TRUE(outcome.scenario) << messages(outcome).front();
  const Scenario& s = *outcome.scenario;
  ASSERT_EQ(s.process_faults.size(), 1u);
  ASSERT_EQ(s.service_faults.size(), 2u);
  EXPECT_EQ(s.service_faults[0], (ServiceFaultSpec{ServiceProcess::kRecorder, 6.0, 9.0}));
  EXPECT_EQ(s.service_faults[1], (ServiceFaultSpec{ServiceProcess::kWorld, 14.0, 16.0}));
  const auto again = parseScenario(ParseInput{toYaml(s), "copy.yaml", "/", "x", {}});
  ASSERT_TRUE(again.scenario);
  EXPECT_EQ(again.scenario->service_faults, s.service_faults);
  EXPECT_EQ(again.scenario->process_faults, s.process_faults);
}

TEST(LoaderTest, ChecksServiceFaults) {
  const std::vector<std::string> m =
      messages(parse("duration_s: 30\n"
                     "faults:\n"
                     "  - {process: clock, type: kill, at_s: 6, until_s: 9}\n"
                     "  - {process: recorder, type: hover, at_s: 6, until_s: 9}\n"
                     "  - {process: recorder, type: kill, at_s: 6}\n"));
  EXPECT_TRUE(
      contains(m, "x.yaml: faults[0].process: expected one of world or recorder, got 'clock'"))
      << ::testing::PrintToString(m);
  EXPECT_TRUE(contains(m,
                       "x.yaml: faults[1].type: expected kill (a service process is only killed "
                       "and restarted)"));
  EXPECT_TRUE(contains(m,
                       "x.yaml: faults[2].until_s: required (sim time of the restart, seconds "
                       "(the run needs the process back))"));
  EXPECT_EQ(m.size(), 3u) << ::testing::PrintToString(m);
  const std::vector<std::string> c =
      messages(parse("duration_s: 30\n"
                     "faults:\n"
                     "  - {process: recorder, type: kill, at_s: 6, until_s: 5}\n"
                     "  - {process: recorder, type: kill, at_s: 20, until_s: 40}\n"
                     "  - {process: recorder, type: kill, at_s: 22, until_s: 25}\n"));
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of the recorder at 6 s).until_s: expected a time "
                       "after at_s (6), got 5"))
      << ::testing::PrintToString(c);
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of the recorder at 20 s).until_s: expected a time "
                       "before the end of the run (duration_s 30), got 40"));
  EXPECT_TRUE(contains(c,
                       "x.yaml: faults (kill of the recorder at 22 s): overlaps the kill at 20 s "
                       "of the same process"));
  EXPECT_EQ(c.size(), 3u) << ::testing::PrintToString(c);
  EXPECT_TRUE(hasProblem(parse("world: {clock: {lockstep: true}}\n"
                               "faults: [{process: world, type: kill, at_s: 6, until_s: 9}]\n"),
                         "x.yaml: faults (kill of the world at 6 s).process: the world cannot be "
                         "restarted in lockstep (world.clock.lockstep): the agents wait for its "
                         "ticks"));
}

TEST(LoaderTest, AsksThePlannerWhichCountsAShapeAllows) {
  const auto rocket = parse("agents: {count: 20, formation: {shape: rocket}}\n");
  ASSERT_EQ(rocket.problems.size(), 1u);
  EXPECT_EQ(rocket.problems[0].field, "agents.formation");
  EXPECT_NE(rocket.problems[0].reason.find("rocket"), std::string::npos);
  EXPECT_EQ(parse("agents: {count: 7, formation: {shape: rectangle}}\n").problems.size(), 1u);
  EXPECT_TRUE(parse("agents: {count: 8, formation: {shape: rectangle}}\n").scenario);
  EXPECT_TRUE(parse("agents: {count: 120, formation: {shape: rocket}}\n").scenario);
  EXPECT_TRUE(hasProblem(parse("agents: {count: 4, radius_m: 1, formation: {spacing_m: 1.5}}\n"),
                         "x.yaml: agents.formation.spacing_m: expected a number > 2 * "
                         "agents.radius_m (2), got 1.5"));
}

TEST(LoaderTest, ChecksExplicitPoints) {
  const std::string head = "agents: {count: 3, formation: {shape: explicit, points: ";
  EXPECT_TRUE(parse(head + "[[0, 0, 0], [2, 0, 0], [0, 2, 0]]}}\n").scenario);
  EXPECT_TRUE(
      hasProblem(parse(head + "[[0, 0, 0], [2, 0, 0]]}}\n"),
                 "x.yaml: agents.formation.points: expected 3 points (agents.count), got 2"));
  EXPECT_TRUE(hasProblem(parse(head + "[[0, 0, 0], [0.1, 0, 0], [0, 2, 0]]}}\n"),
                         "x.yaml: agents.formation.points: two points are 0.1 m apart, closer "
                         "than 2 * agents.radius_m (0.3)"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 3, formation: {shape: explicit}}\n"),
                         "x.yaml: agents.formation.points: required for shape: explicit (one "
                         "[x, y, z] offset per agent)"));
  EXPECT_TRUE(hasProblem(parse("agents: {count: 3, formation: {points: [[0, 0, 0]]}}\n"),
                         "x.yaml: agents.formation.points: only used with shape: explicit "
                         "(shape is cube)"));
}

TEST(LoaderTest, ResolvesTheForestAndTheOctomapPath) {
  const auto density = parse(
      "world: {map: {forest: {region_min: [0, 0, 0], region_max: [10, 20, 6], "
      "density_per_m2: 0.05}}}\n");
  ASSERT_TRUE(density.scenario);
  EXPECT_EQ(density.scenario->world.map.forest.obstacle_count, 10);
  EXPECT_TRUE(
      hasProblem(parse("world: {map: {forest: {obstacle_count: 3, density_per_m2: 0.1}}}\n"),
                 "x.yaml: world.map.forest.density_per_m2: give either obstacle_count or "
                 "density_per_m2, not both"));
  EXPECT_TRUE(hasProblem(parse("world: {map: {forest: {radius_m: [2, 1]}}}\n"),
                         "x.yaml: world.map.forest.radius_m: min 2 is greater than max 1"));
  const auto bt = parse("world: {map: {kind: octomap, octomap_file: maps/a.bt}}\n");
  ASSERT_TRUE(bt.scenario);
  EXPECT_EQ(bt.scenario->world.map.octomap_file, "/base/maps/a.bt");
  EXPECT_TRUE(hasProblem(parse("world: {map: {kind: octomap}}\n"),
                         "x.yaml: world.map.octomap_file: required when kind is octomap (path of "
                         "a .bt file)"));
}

TEST(LoaderTest, LoadScenarioNamesTheFileAndChecksTheOctomapExists) {
  const flip_test::TempDir temp("loader");
  const std::filesystem::path& dir = temp.path();
  const auto file = dir / "bad.yaml";
  std::ofstream(file)
      << "agents: {count: -3}\nworld: {map: {kind: octomap, octomap_file: no.bt}}\n";
  const auto loaded = loadScenario(file);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().message,
            file.string() + ": agents.count: expected an integer in [1, 1000], got -3");
  const auto fixed = loadScenario(file, overrides({"agents.count=3"}));
  ASSERT_FALSE(fixed.ok());
  EXPECT_EQ(fixed.error().message,
            file.string() + ": world.map.octomap_file: no such file: " + (dir / "no.bt").string());
  std::ofstream(dir / "no.bt") << "x";
  const auto not_octomap = loadScenario(file, overrides({"agents.count=3"}));
  ASSERT_FALSE(not_octomap.ok());
  EXPECT_EQ(not_octomap.error().message,
            file.string() +
                ": world.map.octomap_file: not an OctoMap binary file (.bt: its first line "
                "must be '# Octomap OcTree binary file'): " +
                (dir / "no.bt").string());
  std::ofstream(dir / "no.bt") << "# Octomap OcTree binary file\nid OcTree\n";
  EXPECT_TRUE(loadScenario(file, overrides({"agents.count=3"})).ok());
  EXPECT_FALSE(loadScenario(dir / "missing.yaml").ok());
}

TEST(LoaderTest, ASecondYamlDocumentIsAnError) {
  const ParseOutcome outcome = parse("agents: {count: 3}\n---\nagents: {count: 5}\n");
  EXPECT_FALSE(outcome.scenario.has_value());
  EXPECT_TRUE(hasProblem(outcome,
                         "x.yaml: the file holds 2 YAML documents (separated by '---'); a "
                         "scenario is one document"));
  EXPECT_TRUE(parse("---\nagents: {count: 3}\n").scenario.has_value());  // one, marked
}

TEST(LoaderTest, RefusesFifosDevicesAndHugeFilesWithoutReadingThem) {
  const flip_test::TempDir temp("loader");
  const std::filesystem::path fifo = temp / "pipe.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto from_fifo = loadScenario(fifo);  // returns at once: nothing opens the FIFO
  ASSERT_FALSE(from_fifo.ok());
  EXPECT_EQ(from_fifo.error().message, fifo.string() + ": not a regular file");
  const auto from_device = loadScenario("/dev/zero");
  ASSERT_FALSE(from_device.ok());
  EXPECT_EQ(from_device.error().message, "/dev/zero: not a regular file");
  const std::filesystem::path huge = temp / "huge.yaml";
  { std::ofstream create(huge); }
  std::filesystem::resize_file(huge, kMaxScenarioBytes + 1);
  const auto from_huge = loadScenario(huge);
  ASSERT_FALSE(from_huge.ok());
  EXPECT_EQ(from_huge.error().message,
            huge.string() + ": the file has " + std::to_string(kMaxScenarioBytes + 1) +
                " bytes, more than the " + std::to_string(kMaxScenarioBytes) +
                " a scenario may have");
  EXPECT_EQ(loadScenario(temp / "none.yaml").error().message,
            (temp / "none.yaml").string() + ": no such file");
}

}  // namespace
}  // namespace flip::scenario
