// flip_launch command line: every option parsed, and each kind of mistake rejected with a message.
#include "flip/launch/options.hpp"

#include <gtest/gtest.h>

namespace flip::launch {
namespace {

LaunchOptions parsed(const std::vector<std::string>& args) {
  const auto o = parseCommandLine(args);
  EXPECT_TRUE(o.ok()) << o.error().message;
  const auto* options = o.ok() ? std::get_if<LaunchOptions>(&*o) : nullptr;
  EXPECT_NE(options, nullptr);
  return options != nullptr ? *options : LaunchOptions{};
}

bool isHelp(const std::vector<std::string>& args) {
  const auto o = parseCommandLine(args);
  return o.ok() && std::holds_alternative<cli::HelpRequested>(*o);
}

TEST(OptionsTest, ParsesARunWithEveryOption) {
  const LaunchOptions o = parsed({"run",       "s.yaml",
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
  EXPECT_EQ(o.command, Command::kRun);
  EXPECT_EQ(o.scenario, "s.yaml");
  EXPECT_EQ(o.agents, 40);
  EXPECT_EQ(o.out, std::filesystem::path("runs/x"));
  EXPECT_EQ(o.sets, (std::vector<std::string>{"network.default.loss=0.2", "seed=3"}));
  EXPECT_EQ(o.timeout_s, 90.0);
  EXPECT_EQ(o.grace_s, 2.5);
  EXPECT_EQ(o.domain, 42);
  EXPECT_TRUE(o.quiet);
  EXPECT_EQ(o.agent_bin, "/a");
  EXPECT_EQ(o.world_bin, "/w");
  EXPECT_EQ(o.recorder_bin, "/r");
  EXPECT_EQ(o.lock_dir, "/l");
}

TEST(OptionsTest, DefaultsLeaveTheScenarioInCharge) {
  const LaunchOptions o = parsed({"check", "s.yaml", "--set", "seed=2", "--agents", "3"});
  EXPECT_EQ(o.command, Command::kCheck);
  EXPECT_EQ(o.sets, (std::vector<std::string>{"seed=2"}));
  EXPECT_EQ(parsed({"run", "s.yaml", "--timeout", "5", "--timeout", "7"}).timeout_s, 7.0);
  EXPECT_EQ(o.agents, 3);
  EXPECT_FALSE(o.out || o.timeout_s || o.domain);
  EXPECT_EQ(o.grace_s, 5.0);
  EXPECT_EQ(o.agent_nice, 19);
  EXPECT_EQ(parsed({"run", "s.yaml", "--agent-nice", "0"}).agent_nice, 0);
  EXPECT_TRUE(isHelp({}));
  EXPECT_TRUE(isHelp({"help"}));
  EXPECT_TRUE(isHelp({"--help"}));
  EXPECT_TRUE(isHelp({"run", "--help"}));
}

TEST(OptionsTest, ParsesThePartOfARunAcrossHosts) {
  const LaunchOptions o = parsed({"run", "s.yaml", "--part", "2/3", "--peers",
                                  "10.0.0.1,10.0.0.2,10.0.0.3", "--domain", "4", "--stop-on-eof"});
  ASSERT_TRUE(o.part);
  EXPECT_EQ(*o.part, (std::pair{2, 3}));
  EXPECT_EQ(o.peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2", "10.0.0.3"}));
  EXPECT_TRUE(o.stop_on_eof);
  const LaunchOptions h = parsed({"run", "s.yaml", "--hosts", "h.yaml"});
  EXPECT_EQ(h.hosts_file, std::filesystem::path("h.yaml"));
  EXPECT_FALSE(h.part);
}

TEST(OptionsTest, RejectsMistakesWithAMessage) {
  const auto message = [](const std::vector<std::string>& args) {
    const auto o = parseCommandLine(args);
    return o.ok() ? std::string("accepted") : o.error().message;
  };
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"fly", "s.yaml"}, "flip_launch: unknown command 'fly' (expected run, check or help)"},
      {{"run"}, "flip_launch: scenario is required"},
      {{"run", "a.yaml", "b.yaml"}, "flip_launch: The following argument was not expected: b.yaml"},
      {{"run", "s.yaml", "--agents", "0"}, "flip_launch: --agents: Value 0 not in range 1 to 1000"},
      {{"run", "s.yaml", "--agents", "4x"}, "flip_launch: --agents: Value 4x not in range"},
      {{"run", "s.yaml", "--timeout", "-1"}, "flip_launch: --timeout: Value -1 not in range"},
      {{"run", "s.yaml", "--domain", "300"},
       "flip_launch: --domain: Value 300 not in range 0 to 115"},
      {{"run", "s.yaml", "--agent-nice", "20"},
       "flip_launch: --agent-nice: Value 20 not in range 0 to 19"},
      {{"run", "s.yaml", "--set"}, "flip_launch: --set: 1 required TEXT missing"},
      {{"run", "s.yaml", "--fast", "1"}, "flip_launch: The following arguments were not expected"},
      {{"check", "s.yaml", "--out", "d"}, "flip_launch: The following arguments were not expected"},
      {{"run", "s.yaml", "--part", "4/3", "--peers", "a,b,c", "--domain", "3"},
       "flip_launch: --part: expected K/P with 1 <= K <= P (e.g. 2/3), got '4/3'"},
      {{"run", "s.yaml", "--part", "2-3", "--domain", "3"}, "flip_launch: --part: expected K/P"},
      {{"run", "s.yaml", "--part", "2/3", "--peers", "a,b", "--domain", "3"},
       "flip_launch: --peers: --part 2/3 needs 3 addresses, one per part, got 2"},
      {{"run", "s.yaml", "--part", "1/2", "--peers", "a,b"},
       "flip_launch: --part: needs --domain D (every part of the run uses the same)"},
      {{"run", "s.yaml", "--peers", "a,b"}, "flip_launch: --peers: only with --part K/P"},
      {{"run", "s.yaml", "--hosts", "h.yaml", "--part", "1/2", "--peers", "a,b", "--domain", "3"},
       "flip_launch: --hosts: starts every part itself; not with --part"},
  };
  for (const auto& [args, expected] : cases) {
    const std::string got = message(args);
    EXPECT_EQ(got.rfind(expected, 0), 0u) << got;
  }
}

}  // namespace
}  // namespace flip::launch
