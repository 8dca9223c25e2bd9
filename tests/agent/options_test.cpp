// flip_agent's command line: the launcher's arguments parse; mistakes name the option.
#include "flip/agent/options.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

TEST(AgentOptionsTest, ParsesTheLaunchersArguments) {
  const auto o = parseAgentOptions({"--scenario", "/run/scenario.yaml", "--domain", "7", "--index",
                                    "3", "--run-dir", "/run", "--agent-id", "3"});
  ASSERT_TRUE(o.ok()) << o.error().message;
  const auto* options = std::get_if<AgentOptions>(&*o);
  ASSERT_NE(options, nullptr);
  EXPECT_EQ(options->scenario, "/run/scenario.yaml");
  EXPECT_EQ(options->domain, 7u);
  EXPECT_EQ(options->index, 3u);
  EXPECT_EQ(options->agent_id, 3u);
  EXPECT_EQ(options->run_dir, "/run");
}

std::vector<std::string> launcherArgs() {
  return {"--scenario", "s", "--domain", "1", "--index", "2", "--run-dir", "r", "--agent-id", "2"};
}

// launcherArgs() with `key`'s value replaced by `value`, or without `key` when value is empty.
std::vector<std::string> with(const std::string& key, const std::string& value) {
  std::vector<std::string> args;
  const std::vector<std::string> all = launcherArgs();
  for (size_t i = 0; i < all.size(); i += 2) {
    if (all[i] != key) {
      args.insert(args.end(), {all[i], all[i + 1]});
    } else if (!value.empty()) {
      args.insert(args.end(), {all[i], value});
    }
  }
  return args;
}

TEST(AgentOptionsTest, MistakesNameTheOption) {
  std::vector<std::string> extra = launcherArgs();
  extra.insert(extra.end(), {"--speed", "2"});
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {with("--agent-id", ""), "flip_agent: --agent-id is required"},
      {with("--scenario", ""), "flip_agent: --scenario is required"},
      {with("--run-dir", ""), "flip_agent: --run-dir is required"},
      {with("--agent-id", "one"), "flip_agent: --agent-id: Value one not in range"},
      {with("--domain", "999"), "flip_agent: --domain: Value 999 not in range 0 to 232"},
      {extra, "flip_agent: The following arguments were not expected"},
  };
  for (const auto& [args, expected] : cases) {
    const auto o = parseAgentOptions(args);
    ASSERT_FALSE(o.ok()) << expected;
    EXPECT_EQ(o.error().message.rfind(expected, 0), 0u) << o.error().message;
  }
}

TEST(AgentOptionsTest, HelpListsTheOptions) {
  const auto o = parseAgentOptions({"-h"});
  ASSERT_TRUE(o.ok());
  const auto* help = std::get_if<cli::HelpRequested>(&*o);
  ASSERT_NE(help, nullptr);
  EXPECT_NE(help->text.find("--agent-id"), std::string::npos);
}

}  // namespace
}  // namespace flip::agent
