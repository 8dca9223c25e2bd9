// flip_world's command line (docs/processes.md section 2).
#include "flip/sim_world/options.hpp"

#include <gtest/gtest.h>

namespace flip::sim_world {
namespace {

TEST(WorldOptionsTest, ParsesTheLauncherArgumentsInAnyOrder) {
  const Result<WorldOptions> o =
      parseWorldOptions({"--run-dir", "/tmp/run", "--index", "20", "--scenario",
                         "/tmp/run/scenario.yaml", "--domain", "7"});
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->scenario, "/tmp/run/scenario.yaml");
  EXPECT_EQ(o->domain, 7u);
  EXPECT_EQ(o->index, 20u);
  EXPECT_EQ(o->run_dir, "/tmp/run");
}

TEST(WorldOptionsTest, RejectsMissingUnknownRepeatedAndMalformedArguments) {
  const std::vector<std::string> full = {"--scenario", "s", "--domain",  "1",
                                         "--index",    "2", "--run-dir", "r"};
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--scenario", "s", "--domain", "1", "--index", "2"}, "--run-dir: required"},
      {{"--scenario", "s", "--domain", "x", "--index", "2", "--run-dir", "r"},
       "--domain: expected"},
      {{"--scenario", "s", "--domain", "300", "--index", "2", "--run-dir", "r"},
       "--domain: expected"},
      {{"--scenario", "s", "--domain", "1", "--index", "-2", "--run-dir", "r"},
       "--index: expected"},
      {{"--scenario", "s", "--scenario", "t", "--domain", "1", "--index", "2", "--run-dir", "r"},
       "--scenario: given twice"},
      {{"--scenario", "s", "--domain", "1", "--index", "2", "--run-dir", "r", "--agent-id", "3"},
       "--agent-id: unknown argument"},
      {{"--scenario", "s", "--domain", "1", "--index", "2", "--run-dir"},
       "--run-dir: missing value"},
  };
  EXPECT_TRUE(parseWorldOptions(full).ok());
  for (const Case& c : cases) {
    const Result<WorldOptions> o = parseWorldOptions(c.args);
    ASSERT_FALSE(o.ok()) << c.message;
    EXPECT_EQ(o.error().message.rfind(c.message, 0), 0u) << o.error().message;
  }
}

TEST(WorldOptionsTest, HelpGivesTheUsage) {
  const Result<WorldOptions> o = parseWorldOptions({"--help"});
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.error().message, worldUsage());
}

}  // namespace
}  // namespace flip::sim_world
