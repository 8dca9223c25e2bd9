// flip_launch command line: every option parsed, and each kind of mistake rejected with a message.
#include "flip/launch/options.hpp"

#include <gtest/gtest.h>

namespace flip::launch {
namespace {

TEST(OptionsTest, ParsesARunWithEveryOption) {
  const auto o = parseCommandLine({"run",       "s.yaml",
                                   "--agents",  "40",
                                   "--out",     "runs/x",
                                   "--set",     "network.default.loss=0.2",
                                   "--timeout", "90",
                                   "--set",     "seed=3",
                                   "--grace",   "2.5",
                                   "--domain",  "42",
                                   "--quiet",   "--agent-bin",
                                   "/a",        "--world-bin",
                                   "/w",        "--recorder-bin",
                                   "/r",        "--lock-dir",
                                   "/l"});
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->command, Command::kRun);
  EXPECT_EQ(o->scenario, "s.yaml");
  EXPECT_EQ(o->agents, 40);
  EXPECT_EQ(o->out, std::filesystem::path("runs/x"));
  EXPECT_EQ(o->sets, (std::vector<std::string>{"network.default.loss=0.2", "seed=3"}));
  EXPECT_EQ(o->timeout_s, 90.0);
  EXPECT_EQ(o->grace_s, 2.5);
  EXPECT_EQ(o->domain, 42);
  EXPECT_TRUE(o->quiet);
  EXPECT_EQ(o->agent_bin, "/a");
  EXPECT_EQ(o->world_bin, "/w");
  EXPECT_EQ(o->recorder_bin, "/r");
  EXPECT_EQ(o->lock_dir, "/l");
}

TEST(OptionsTest, DefaultsLeaveTheScenarioInCharge) {
  const auto o = parseCommandLine({"check", "s.yaml"});
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o->command, Command::kCheck);
  EXPECT_FALSE(o->agents || o->out || o->timeout_s || o->domain);
  EXPECT_EQ(o->grace_s, 5.0);
  EXPECT_EQ(parseCommandLine({})->command, Command::kHelp);
  EXPECT_EQ(parseCommandLine({"--help"})->command, Command::kHelp);
}

TEST(OptionsTest, RejectsMistakesWithAMessage) {
  const auto message = [](const std::vector<std::string>& args) {
    const auto o = parseCommandLine(args);
    return o.ok() ? std::string("accepted") : o.error().message;
  };
  EXPECT_EQ(message({"fly", "s.yaml"}),
            "flip_launch: unknown command 'fly' (expected run or check)");
  EXPECT_EQ(message({"run"}), "flip_launch: missing SCENARIO (a .yaml file)");
  EXPECT_EQ(message({"run", "a.yaml", "b.yaml"}), "flip_launch: unexpected argument 'b.yaml'");
  EXPECT_EQ(message({"run", "s.yaml", "--agents", "0"}),
            "flip_launch: --agents: expected an integer >= 1, got 0");
  EXPECT_EQ(message({"run", "s.yaml", "--agents", "4x"}),
            "flip_launch: --agents: expected an integer >= 1, got 4x");
  EXPECT_EQ(message({"run", "s.yaml", "--timeout", "-1"}),
            "flip_launch: --timeout: expected seconds > 0, got -1");
  EXPECT_EQ(message({"run", "s.yaml", "--domain", "300"}),
            "flip_launch: --domain: expected 0..115, got 300");
  EXPECT_EQ(message({"run", "s.yaml", "--set"}), "flip_launch: --set: expected a value");
  EXPECT_EQ(message({"run", "s.yaml", "--fast", "1"}), "flip_launch: unknown option '--fast'");
}

}  // namespace
}  // namespace flip::launch
