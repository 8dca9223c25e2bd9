// Sweep files: every problem of the file's own fields is listed with its field, the grid expands
// in a fixed order to unique run ids (the runs' scenarios: tests/sweep/sweep_check_test.cpp).
#include <gtest/gtest.h>

#include "flip/scenario/sweep.hpp"
#include "flip_test/temp_dir.hpp"

#include <fstream>
#include <set>

namespace flip::scenario {
namespace {

namespace fs = std::filesystem;

SweepParseOutcome parse(const std::string& text) {
  return parseSweep({text, "s.yaml", FLIP_SCENARIO_DIR, FLIP_SCENARIO_DIR "/..", "s"});
}

std::vector<std::string> messages(const SweepParseOutcome& o) {
  std::vector<std::string> out;
  for (const Problem& p : o.problems) out.push_back(p.toString());
  return out;
}

bool has(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

TEST(SweepTest, ListsEveryProblemOfTheFileWithItsField) {
  const auto o = parse(
      "name: 'a b'\n"
      "base: [smoke20.yaml, missing.yaml]\n"
      "axes:\n"
      "  network.default.loss: [0, 0.1, 0]\n"
      "  agents.count: 20\n"
      "  seed: [1, 2]\n"
      "cells: [{agents.count: 3}]\n"
      "seeds: [1, one, 1]\n"
      "jobs: 0\n"
      "timeout_s: -5\n"
      "axis: {}\n");
  EXPECT_FALSE(o.spec);
  const auto lines = messages(o);
  const std::string name_problem =
      "s.yaml: name: expected letters, digits, '-', '_' or '.' (it names the sweep directory), "
      "got 'a b'";
  const std::string base_problem =
      "s.yaml: base[1]: no scenario file 'missing.yaml' beside the sweep file or in the project";
  for (const std::string& expected : std::vector<std::string>{
           name_problem,
           base_problem,
           std::string("s.yaml: axes.network.default.loss[2]: '0' is listed twice (the cells "
                       "would repeat)"),
           "s.yaml: axes.agents.count: expected a list of 1 to 1000 values, got 20",
           "s.yaml: axes.seed: the seed is set by `seeds`, not by an axis",
           "s.yaml: cells: a sweep has axes (a full grid) or cells (an explicit list), not both",
           "s.yaml: seeds[1]: expected an integer in [0, 2^64), got 'one'",
           "s.yaml: seeds[2]: 1 is listed twice (the runs would repeat)",
           "s.yaml: jobs: expected an integer in [1, 64], got 0",
           "s.yaml: axis: unknown key (did you mean 'axes'?)",
       }) {
    EXPECT_TRUE(has(lines, expected)) << expected;
  }
  EXPECT_EQ(lines.size(), 11u);  // and timeout_s
}

TEST(SweepTest, RequiresABaseAndSeedsAndRefusesNonsense) {
  EXPECT_TRUE(has(messages(parse("axes: {agents.count: [2]}\n")),
                  "s.yaml: base: required: the scenario file (or a list of them) every cell starts "
                  "from"));
  EXPECT_TRUE(has(messages(parse("base: smoke20.yaml\n")),
                  "s.yaml: seeds: required: the list of scenario seeds each cell flies with "
                  "([1, 2, 3])"));
  EXPECT_FALSE(parse("- 1\n- 2\n").problems.empty());
  EXPECT_FALSE(parse("base: smoke20.yaml\nseeds: [1]\n---\nbase: x\n").problems.empty());
  EXPECT_TRUE(messages(parse("base: [smoke20.yaml\n")).front().rfind("s.yaml: line ", 0) == 0);
  // A grid of more than kMaxSweepRuns runs is refused before anything is expanded.
  std::string big = "base: smoke20.yaml\nseeds: [1, 2, 3, 4, 5]\naxes:\n";
  for (const char* key : {"agents.count", "duration_s", "timeout_s"}) {
    big += std::string("  ") + key + ": [";
    for (int i = 1; i <= 30; ++i) big += (i > 1 ? ", " : "") + std::to_string(i + 10);
    big += "]\n";
  }
  EXPECT_TRUE(has(messages(parse(big)),
                  "s.yaml: axes: the sweep has more than 20000 runs (bases x cells x seeds); "
                  "split it"));
}

TEST(SweepTest, ExpandsTheGridFirstAxisOutermostWithSeedsInnermost) {
  const auto o = parse(
      "name: grid\n"
      "base: smoke20.yaml\n"
      "axes:\n"
      "  network.default.loss: [0, 0.3]\n"
      "  network.default.latency_ms: [0, 100, 200]\n"
      "set: {world.clock.real_time_factor: 4}\n"
      "seeds: [7, 8]\n");
  ASSERT_TRUE(o.spec) << messages(o).front();
  const std::vector<SweepRun> runs = expandSweep(*o.spec);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].id, "000-loss=0_latency_ms=0-s7");
  EXPECT_EQ(runs[1].id, "000-loss=0_latency_ms=0-s8");
  EXPECT_EQ(runs[2].id, "001-loss=0_latency_ms=100-s7");
  EXPECT_EQ(runs[11].id, "005-loss=0.3_latency_ms=200-s8");
  EXPECT_EQ(runs[11].cell, 5);
  EXPECT_EQ(runs[11].label, "loss=0.3 latency_ms=200");
  const std::vector<Override> sets = runs[11].overrides();
  ASSERT_EQ(sets.size(), 4u);
  EXPECT_EQ(sets[0].path, "world.clock.real_time_factor");  // the fixed set comes first
  EXPECT_EQ(sets[1].path + "=" + sets[1].value, "network.default.loss=0.3");
  EXPECT_EQ(sets[2].value, "200");
  EXPECT_EQ(sets[3].path + "=" + sets[3].value, "seed=8");
  std::set<std::string> ids;
  for (const SweepRun& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
}

TEST(SweepTest, ExplicitCellsAndSeveralBasesNameTheirRuns) {
  const auto o = parse(
      "base: [smoke20.yaml, cube40.yaml]\n"
      "cells:\n"
      "  - {planner.method: flip}\n"
      "  - {agents.formation: {shape: heart, spacing_m: 1.8}}\n"
      "seeds: [1]\n");
  ASSERT_TRUE(o.spec) << messages(o).front();
  const std::vector<SweepRun> runs = expandSweep(*o.spec);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].id, "000-smoke20_method=flip-s1");
  EXPECT_EQ(runs[2].base_label, "cube40");
  EXPECT_EQ(runs[3].label, "base=cube40 formation={shape: heart, spacing_m: 1.8}");
  EXPECT_EQ(runs[3].id, "003-cube40_formation#3-s1");  // a map by its cell's index
}

TEST(SweepTest, AMapValueOfAnAxisIsNamedByItsPlaceInTheRunId) {
  const auto o = parse(
      "base: smoke20.yaml\n"
      "axes:\n"
      "  world.map: [{kind: empty}, {kind: forest}]\n"
      "  planner.method: [flip]\n"
      "seeds: [1]\n");
  ASSERT_TRUE(o.spec) << messages(o).front();
  const std::vector<SweepRun> runs = expandSweep(*o.spec);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].id, "001-map#1_method=flip-s1");
  EXPECT_EQ(runs[1].label, "map={kind: forest} method=flip");
}

TEST(SweepTest, LoadsAFileAndRefusesWhatIsNotOne) {
  flip_test::TempDir tmp("sweep");
  std::ofstream(tmp.path() / "ok.yaml") << "base: scenarios/smoke20.yaml\nseeds: [1]\n";
  const auto loaded = loadSweep(tmp.path() / "ok.yaml", FLIP_SCENARIO_DIR "/..");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;  // found in the project's scenarios/
  EXPECT_EQ(loaded->name, "ok");
  EXPECT_EQ(loaded->bases.front().filename(), "smoke20.yaml");
  EXPECT_FALSE(loadSweep(tmp.path() / "none.yaml", "").ok());
  EXPECT_FALSE(loadSweep(tmp.path(), "").ok());
}

}  // namespace
}  // namespace flip::scenario
