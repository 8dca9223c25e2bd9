// flip_recorder's command line: the launcher's arguments parse, and every problem names its
// argument.
#include "flip/recorder/options.hpp"

#include <gtest/gtest.h>

namespace flip::recorder {
namespace {

std::vector<std::string> launcherArgs() {
  return {"--scenario", "/run/scenario.yaml", "--domain", "7", "--index", "21", "--run-dir", "/run"};
}

TEST(OptionsTest, ParsesTheLaunchersArguments) {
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

TEST(OptionsTest, NamesTheArgumentAtFault) {
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  std::vector<Case> cases;
  std::vector<std::string> a = launcherArgs();
  a[3] = "x";
  cases.push_back({a, "--domain: expected an integer"});
  a = launcherArgs();
  a[5] = "-1";
  cases.push_back({a, "--index: expected an integer"});
  a = launcherArgs();
  a.erase(a.begin(), a.begin() + 2);
  cases.push_back({a, "--scenario: required"});
  a = launcherArgs();
  a.pop_back();
  cases.push_back({a, "--run-dir: missing value"});
  a = launcherArgs();
  a.push_back("--agents");
  cases.push_back({a, "unknown argument '--agents'"});
  for (const Case& c : cases) {
    const Result<Options> o = parseOptions(c.args);
    ASSERT_FALSE(o.ok()) << c.expected;
    EXPECT_NE(o.error().message.find(c.expected), std::string::npos) << o.error().message;
  }
}

}  // namespace
}  // namespace flip::recorder
