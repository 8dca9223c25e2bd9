// --set overrides: applied by dotted path before validation, and their own problems (syntax, paths,
// bad values, unknown keys) reported against the --set argument.
#include "flip/scenario/loader.hpp"

#include <gtest/gtest.h>

namespace flip::scenario {
namespace {

constexpr const char* kBase =
    "agents: {count: 4}\n"
    "faults: [{agent: 1, type: hover, at_s: 2}]\n";

ParseOutcome parseWith(const std::vector<std::string>& sets, const std::string& text = kBase) {
  ParseInput input{text, "x.yaml", "/base", "x", {}};
  for (const auto& s : sets) {
    auto o = parseOverride(s);
    EXPECT_TRUE(o.ok()) << o.error().message;
    if (o) input.overrides.push_back(*o);
  }
  return parseScenario(input);
}

std::string only(const ParseOutcome& outcome) {
  if (outcome.problems.size() != 1) {
    return "expected one problem, got " + std::to_string(outcome.problems.size());
  }
  return outcome.problems[0].toString();
}

TEST(OverrideTest, SplitsKeyAndValue) {
  const auto o = parseOverride("network.default.loss=0.2");
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o->path, "network.default.loss");
  EXPECT_EQ(o->value, "0.2");
  EXPECT_EQ(parseOverride("name=a=b")->value, "a=b");
  EXPECT_EQ(parseOverride("agents.count").error().message,
            "--set agents.count: expected key=value, e.g. agents.count=40");
  EXPECT_FALSE(parseOverride("=3").ok());
}

TEST(OverrideTest, AppliesValuesByDottedPathBeforeValidation) {
  const auto outcome =
      parseWith({"agents.count=40", "network.default.loss=0.2", "agents.start_center=[1, 2, 3]",
                 "faults[0].at_s=5", "agents.formation.shape=heart", "world.clock.lockstep=true",
                 "planner.max_vel=1.7", "name=renamed"});
  ASSERT_TRUE(outcome.scenario) << only(outcome);
  const Scenario& s = *outcome.scenario;
  EXPECT_EQ(s.agents.count, 40);
  EXPECT_DOUBLE_EQ(s.network.default_link.loss, 0.2);
  EXPECT_EQ(s.agents.start_center, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(s.faults[0].at_s, 5.0);
  EXPECT_EQ(s.agents.formation.shape, FormationShape::kHeart);
  EXPECT_TRUE(s.world.clock.lockstep);
  EXPECT_DOUBLE_EQ(s.planner.overrides.at("max_vel"), 1.7);
  EXPECT_EQ(s.name, "renamed");
}

TEST(OverrideTest, LaterOverridesWin) {
  const auto outcome = parseWith({"agents.count=7", "agents.count=9"});
  ASSERT_TRUE(outcome.scenario);
  EXPECT_EQ(outcome.scenario->agents.count, 9);
}

TEST(OverrideTest, BlamesBadValuesOnTheArgument) {
  EXPECT_EQ(only(parseWith({"agents.count=-3"})),
            "--set agents.count=-3: agents.count: expected an integer in [1, 1000], got -3");
  EXPECT_EQ(only(parseWith({"agents.start_center=[1, 2]"})),
            "--set agents.start_center=[1, 2]: agents.start_center: expected 3 numbers [x, y, z], "
            "got a sequence of 2 items");
  EXPECT_EQ(only(parseWith({"agents.formation={shape: cube, size: 3}"})),
            "--set agents.formation={shape: cube, size: 3}: agents.formation.size: unknown key");
}

TEST(OverrideTest, ReportsUnknownKeysItCreates) {
  EXPECT_EQ(only(parseWith({"agents.cont=40"})),
            "--set agents.cont=40: agents.cont: unknown key (did you mean 'count'?)");
  EXPECT_EQ(only(parseWith({"netwrk.default.loss=0.2"})),
            "--set netwrk.default.loss=0.2: netwrk: unknown key (did you mean 'network'?)");
}

TEST(OverrideTest, AHugeUnknownKeyGetsNoSuggestion) {
  const std::string key(100000, 'c');
  const ParseOutcome outcome = parseWith({"agents." + key + "=1"});
  ASSERT_EQ(outcome.problems.size(), 1u);
  EXPECT_EQ(outcome.problems[0].reason, "unknown key");
}

TEST(OverrideTest, ReportsPathsThatDoNotFitTheDocument) {
  EXPECT_EQ(only(parseWith({"agents..count=1"})),
            "--set agents..count=1: expected a dotted path of names like agents.count, got "
            "'agents..count'");
  EXPECT_EQ(
      only(parseWith({"faults[3].at_s=1"})),
      "--set faults[3].at_s=1: faults[3].at_s: index 3 is out of range: faults has 1 entries");
  // An index no list can have is refused, not parsed into an overflow.
  EXPECT_EQ(only(parseWith({"faults[99999999999999999999].at_s=1"})),
            "--set faults[99999999999999999999].at_s=1: index [99999999999999999999] in "
            "'faults[99999999999999999999].at_s' is out of range");
  EXPECT_EQ(only(parseWith({"faults[123456789].at_s=1"})),
            "--set faults[123456789].at_s=1: faults[123456789].at_s: index 123456789 is out of "
            "range: faults has 1 entries");
  EXPECT_EQ(only(parseWith({"agents.count.x=1"})),
            "--set agents.count.x=1: agents.count.x: cannot set 'x': agents.count is 4, not a map");
  EXPECT_EQ(only(parseWith({"agents[0]=1"})),
            "--set agents[0]=1: agents[0]: agents is a map, not a sequence");
  EXPECT_EQ(only(parseWith({"agents.count="})),
            "--set agents.count=: agents.count: expected a value after '='");
  EXPECT_EQ(only(parseWith({"agents.count=[1"}))
                .rfind("--set agents.count=[1: agents.count: "
                       "cannot read the value as YAML",
                       0),
            0u);
}

TEST(OverrideTest, ListsOverrideAndFileProblemsTogether) {
  const auto outcome =
      parseWith({"agents.count=0", "recorder.rate_hz=-1"}, "agents: {count: 4, radius_m: 0}\n");
  ASSERT_EQ(outcome.problems.size(), 3u);
  EXPECT_EQ(outcome.problems[0].source, "--set agents.count=0");
  EXPECT_EQ(outcome.problems[1].source, "x.yaml");
  EXPECT_EQ(outcome.problems[1].field, "agents.radius_m");
  EXPECT_EQ(outcome.problems[2].source, "--set recorder.rate_hz=-1");
}

TEST(OverrideTest, CreatesMissingSections) {
  const auto outcome = parseWith({"world.map.forest.obstacle_count=3"}, "agents: {count: 2}\n");
  ASSERT_TRUE(outcome.scenario) << only(outcome);
  EXPECT_EQ(outcome.scenario->world.map.forest.obstacle_count, 3);
}

}  // namespace
}  // namespace flip::scenario
