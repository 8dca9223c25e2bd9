// Every run of a sweep checked as `flip check` checks it: a problem an override caused is blamed on
// the sweep file's field, a placement problem on the run it stopped; the shipped experiment sweeps
// (scenarios/experiments/, docs/results.md) check clean.
#include <gtest/gtest.h>

#include "flip/scenario/sweep.hpp"
#include "flip/sweep/sweep_check.hpp"

#include <filesystem>

namespace flip::sweep {
namespace {

namespace fs = std::filesystem;
using scenario::expandSweep;
using scenario::loadSweep;
using scenario::SweepRun;

scenario::SweepParseOutcome parseFile(const std::string& text) {
  return scenario::parseSweep({text, "s.yaml", FLIP_SCENARIO_DIR, FLIP_SCENARIO_DIR "/..", "s"});
}

std::vector<std::string> messages(const scenario::SweepParseOutcome& o) {
  std::vector<std::string> out;
  for (const scenario::Problem& p : o.problems) out.push_back(p.toString());
  return out;
}

TEST(SweepCheckTest, ChecksEveryRunsScenarioBlamingTheSweepField) {
  const auto o = parseFile(
      "base: smoke20.yaml\n"
      "axes:\n"
      "  network.default.loss: [0, 1.5]\n"
      "  agents.cuont: [3]\n"
      "set: {world.clock.real_time_factor: -1}\n"
      "seeds: [1, 2]\n");
  ASSERT_TRUE(o.spec) << messages(o).front();
  std::vector<SweepRun> runs = expandSweep(*o.spec);
  const Status checked = checkRuns(runs, "s.yaml");
  ASSERT_FALSE(checked.ok());
  // Each distinct problem once, however many runs share it.
  EXPECT_EQ(checked.error().message,
            "s.yaml: axes.agents.cuont[0]: agents.cuont: unknown key (did you mean 'count'?)\n"
            "s.yaml: set.world.clock.real_time_factor: world.clock.real_time_factor: expected a "
            "number in (0, 100], got -1\n"
            "s.yaml: axes.network.default.loss[1]: network.default.loss: expected a number in "
            "[0, 1], got 1.5");
}

TEST(SweepCheckTest, ACleanSweepNotesEachRunsTimeout) {
  const auto o = parseFile("base: smoke20.yaml\naxes: {timeout_s: [100, 200]}\nseeds: [1]\n");
  ASSERT_TRUE(o.spec);
  std::vector<SweepRun> runs = expandSweep(*o.spec);
  ASSERT_TRUE(checkRuns(runs, "s.yaml").ok());
  EXPECT_DOUBLE_EQ(runs[0].scenario_timeout_s, 100.0);
  EXPECT_DOUBLE_EQ(runs[1].scenario_timeout_s, 200.0);
}

TEST(SweepCheckTest, TheShippedExperimentSweepsCheckClean) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(FLIP_SCENARIO_DIR "/experiments")) {
    if (entry.path().extension() != ".yaml") continue;
    const auto spec = loadSweep(entry.path(), FLIP_SCENARIO_DIR "/..");
    ASSERT_TRUE(spec.ok()) << entry.path() << ": " << spec.error().message;
    std::vector<SweepRun> runs = expandSweep(*spec);
    const Status s = checkRuns(runs, entry.path().string());
    EXPECT_TRUE(s.ok()) << s.error().message;
    ++checked;
  }
  EXPECT_GE(checked, 7);  // the paper's evaluation, docs/results.md
}

TEST(SweepCheckTest, APlacementProblemNamesTheRunItStopped) {
  // A random 3D formation spreads about 4 m around its centre: at 2.5 m some agents start below
  // the ground.
  const auto o =
      parseFile("base: smoke20.yaml\naxes: {agents.formation.shape: [cube, random]}\nseeds: [1]\n");
  ASSERT_TRUE(o.spec) << messages(o).front();
  std::vector<SweepRun> runs = expandSweep(*o.spec);
  const Status checked = checkRuns(runs, "s.yaml");
  ASSERT_FALSE(checked.ok());
  EXPECT_EQ(checked.error().message.rfind("s.yaml: run 001-shape=random-s1: " FLIP_SCENARIO_DIR
                                          "/smoke20.yaml: agents.start_center: agent ",
                                          0),
            0u)
      << checked.error().message;
  EXPECT_NE(checked.error().message.find("below the ground"), std::string::npos);
}

}  // namespace
}  // namespace flip::sweep
