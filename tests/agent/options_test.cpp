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

TEST(AgentOptionsTest, MistakesNameTheOption) {
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--scenario", "s"}, "flip_agent: --agent-id is required"},
      {{"--agent-id", "1"}, "flip_agent: --scenario is required"},
      {{"--scenario", "s", "--agent-id", "one"}, "flip_agent: --agent-id: Value one not in range"},
      {{"--scenario", "s", "--agent-id", "1", "--domain", "999"},
       "flip_agent: --domain: Value 999 not in range 0 to 232"},
      {{"--scenario", "s", "--agent-id", "1", "--speed", "2"},
       "flip_agent: The following arguments were not expected"},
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
