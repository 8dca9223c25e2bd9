// flip_world's command line (docs/processes.md section 2).
#include "flip/sim_world/options.hpp"

#include <gtest/gtest.h>

namespace flip::sim_world {
namespace {

WorldOptions parsed(const std::vector<std::string>& args) {
  const auto o = parseWorldOptions(args);
  EXPECT_TRUE(o.ok()) << o.error().message;
  const auto* options = o.ok() ? std::get_if<WorldOptions>(&*o) : nullptr;
  EXPECT_NE(options, nullptr);
  return options != nullptr ? *options : WorldOptions{};
}

TEST(WorldOptionsTest, ParsesTheLauncherArgumentsInAnyOrder) {
  const WorldOptions o = parsed({"--run-dir", "/tmp/run", "--index", "20", "--scenario",
                                 "/tmp/run/scenario.yaml", "--domain", "7"});
  EXPECT_EQ(o.scenario, "/tmp/run/scenario.yaml");
  EXPECT_EQ(o.domain, 7u);
  EXPECT_EQ(o.index, 20u);
  EXPECT_EQ(o.run_dir, "/tmp/run");
}

TEST(WorldOptionsTest, RejectsMissingUnknownRepeatedAndMalformedArguments) {
  const std::vector<std::string> full = {"--scenario", "s", "--domain",  "1",
                                         "--index",    "2", "--run-dir", "r"};
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--scenario", "s", "--domain", "1", "--index", "2"}, "flip_world: --run-dir is required"},
      {{"--scenario", "s", "--domain", "x", "--index", "2", "--run-dir", "r"},
       "flip_world: --domain: Value x not in range 0 to 232"},
      {{"--scenario", "s", "--domain", "300", "--index", "2", "--run-dir", "r"},
       "flip_world: --domain: Value 300 not in range 0 to 232"},
      {{"--scenario", "s", "--domain", "1", "--index", "-2", "--run-dir", "r"},
       "flip_world: --index: Value -2 not in range"},
      {{"--scenario", "s", "--scenario", "t", "--domain", "1", "--index", "2", "--run-dir", "r"},
       "flip_world: --scenario: At Most 1 required but received 2"},
      {{"--scenario", "s", "--domain", "1", "--index", "2", "--run-dir", "r", "--agent-id", "3"},
       "flip_world: The following arguments were not expected: 3 --agent-id"},
      {{"--scenario", "s", "--domain", "1", "--index", "2", "--run-dir"},
       "flip_world: --run-dir: 1 required TEXT missing"},
  };
  EXPECT_TRUE(parseWorldOptions(full).ok());
  for (const Case& c : cases) {
    const auto o = parseWorldOptions(c.args);
    ASSERT_FALSE(o.ok()) << c.message;
    EXPECT_EQ(o.error().message.rfind(c.message, 0), 0u) << o.error().message;
  }
}

TEST(WorldOptionsTest, HelpGivesTheUsageOfEveryOption) {
  for (const char* flag : {"--help", "-h"}) {
    const auto o = parseWorldOptions({flag});
    ASSERT_TRUE(o.ok()) << o.error().message;
    const auto* help = std::get_if<cli::HelpRequested>(&*o);
    ASSERT_NE(help, nullptr);
    for (const char* option : {"--scenario", "--domain", "--index", "--run-dir"}) {
      EXPECT_NE(help->text.find(option), std::string::npos) << help->text;
    }
  }
}

}  // namespace
}  // namespace flip::sim_world
