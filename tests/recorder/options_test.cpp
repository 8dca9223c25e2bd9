// flip_recorder's command line: the launcher's arguments parse, and every problem names its
// argument.
#include "flip/recorder/options.hpp"

#include <gtest/gtest.h>

namespace flip::recorder {
namespace {

std::vector<std::string> launcherArgs() {
  return {"--scenario", "/run/scenario.yaml", "--domain", "7", "--index", "21", "--run-dir", "/run"};
}

TEST(RecorderOptionsTest, ParsesTheLaunchersArguments) {
  const Result<Options> o = parseOptions(launcherArgs());
  ASSERT_TRUE(o.ok()) << o.error().message;
  EXPECT_EQ(o->scenario, "/run/scenario.yaml");
  EXPECT_EQ(o->domain, 7u);
  EXPECT_EQ(o->index, 21u);
  EXPECT_EQ(o->run_dir, "/run");
  EXPECT_TRUE(o->positions);
  std::vector<std::string> args = launcherArgs();
  args.push_back("--no-positions");
  EXPECT_FALSE(parseOptions(args)->positions);
}

TEST(RecorderOptionsTest, NamesTheArgumentAtFault) {
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--scenario", "s.yaml", "--domain", "x", "--index", "1", "--run-dir", "/r"},
       "--domain: expected an integer"},
      {{"--scenario", "s.yaml", "--domain", "3", "--index", "-1", "--run-dir", "/r"},
       "--index: expected an integer"},
      {{"--domain", "3", "--index", "1", "--run-dir", "/r"}, "--scenario: required"},
      {{"--scenario", "s.yaml", "--domain", "3", "--index", "1", "--run-dir"},
       "--run-dir: missing value"},
      {{"--scenario", "s.yaml", "--domain", "3", "--index", "1", "--run-dir", "/r", "--agents"},
       "unknown argument '--agents'"},
      {{"--scenario", "s.yaml", "--domain", "300", "--index", "1", "--run-dir", "/r"},
       "--domain: expected an integer in [0, 232]"},
  };
  for (const Case& c : cases) {
    const Result<Options> o = parseOptions(c.args);
    ASSERT_FALSE(o.ok()) << c.expected;
    EXPECT_NE(o.error().message.find(c.expected), std::string::npos) << o.error().message;
  }
}

}  // namespace
}  // namespace flip::recorder
