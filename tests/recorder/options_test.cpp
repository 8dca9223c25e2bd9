// flip_recorder's command line: the launcher's arguments parse, and every problem names its
// argument.
#include "flip/recorder/options.hpp"

#include <gtest/gtest.h>

namespace flip::recorder {
namespace {

std::vector<std::string> launcherArgs() {
  return {"--scenario", "/run/scenario.yaml", "--domain", "7", "--index",
          "21",         "--run-dir",          "/run"};
}

Options parsed(const std::vector<std::string>& args) {
  const auto o = parseOptions(args);
  EXPECT_TRUE(o.ok()) << o.error().message;
  const auto* options = o.ok() ? std::get_if<Options>(&*o) : nullptr;
  EXPECT_NE(options, nullptr);
  return options != nullptr ? *options : Options{};
}

TEST(RecorderOptionsTest, ParsesTheLaunchersArguments) {
  const Options o = parsed(launcherArgs());
  EXPECT_EQ(o.scenario, "/run/scenario.yaml");
  EXPECT_EQ(o.domain, 7u);
  EXPECT_EQ(o.index, 21u);
  EXPECT_EQ(o.run_dir, "/run");
  EXPECT_TRUE(o.positions);
  std::vector<std::string> args = launcherArgs();
  args.push_back("--no-positions");
  EXPECT_FALSE(parsed(args).positions);
}

TEST(RecorderOptionsTest, HelpListsTheOptions) {
  const auto o = parseOptions({"--help"});
  ASSERT_TRUE(o.ok());
  const auto* help = std::get_if<cli::HelpRequested>(&*o);
  ASSERT_NE(help, nullptr);
  EXPECT_NE(help->text.find("--no-positions"), std::string::npos) << help->text;
}

TEST(RecorderOptionsTest, NamesTheArgumentAtFault) {
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--scenario", "s.yaml", "--domain", "x", "--index", "1", "--run-dir", "/r"},
       "flip_recorder: --domain: Value x not in range 0 to 232"},
      {{"--scenario", "s.yaml", "--domain", "3", "--index", "-1", "--run-dir", "/r"},
       "flip_recorder: --index: Value -1 not in range"},
      {{"--domain", "3", "--index", "1", "--run-dir", "/r"},
       "flip_recorder: --scenario is required"},
      {{"--scenario", "s.yaml", "--domain", "3", "--index", "1", "--run-dir"},
       "flip_recorder: --run-dir: 1 required TEXT missing"},
      {{"--scenario", "s.yaml", "--domain", "3", "--index", "1", "--run-dir", "/r", "--agents"},
       "flip_recorder: The following argument was not expected: --agents"},
      {{"--scenario", "s.yaml", "--domain", "300", "--index", "1", "--run-dir", "/r"},
       "flip_recorder: --domain: Value 300 not in range 0 to 232"},
  };
  for (const Case& c : cases) {
    const auto o = parseOptions(c.args);
    ASSERT_FALSE(o.ok()) << c.expected;
    EXPECT_NE(o.error().message.find(c.expected), std::string::npos) << o.error().message;
  }
}

}  // namespace
}  // namespace flip::recorder
