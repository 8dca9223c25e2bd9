// Run directory files: naming and creation, atomic writes, lenient JSON reads, the status line,
// process descriptions, processes.json and the summary table.
#include "flip/launch/run_files.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <optional>
#include <set>
#include <thread>
#include <vector>

namespace flip::launch {
namespace {

class RunFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    previous_ = std::filesystem::current_path();
    std::filesystem::current_path(dir_);
  }
  void TearDown() override { std::filesystem::current_path(previous_); }
  flip_test::TempDir temp_{"run_files"};
  const std::filesystem::path dir_ = temp_.path();
  std::filesystem::path previous_;
};

TEST_F(RunFilesTest, NamesDefaultRunDirectoriesByScenarioAndTime) {
  std::tm t{};
  t.tm_year = 2025 - 1900;
  t.tm_mon = 2;
  t.tm_mday = 4;
  t.tm_hour = 5;
  t.tm_min = 6;
  t.tm_sec = 7;
  t.tm_isdst = -1;
  const std::time_t when = std::mktime(&t);
  const auto first = createRunDir(std::nullopt, "smoke20", when);
  const auto second = createRunDir(std::nullopt, "smoke20", when);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->dir, std::filesystem::current_path() / "runs/smoke20-20250304-050607");
  EXPECT_EQ(second->dir, std::filesystem::current_path() / "runs/smoke20-20250304-050607-2");
  EXPECT_TRUE(std::filesystem::is_directory(first->logs()));
}

TEST_F(RunFilesTest, LaunchersStartedTogetherNeverShareARunDirectory) {
  constexpr int kLaunchers = 8;
  std::vector<std::optional<Result<RunPaths>>> got(kLaunchers);
  std::vector<std::thread> threads;
  for (int i = 0; i < kLaunchers; ++i) {
    threads.emplace_back([&got, i] { got[i] = createRunDir(std::nullopt, "race", 1000); });
  }
  for (std::thread& t : threads) t.join();
  std::set<std::filesystem::path> dirs;
  for (const auto& r : got) {
    ASSERT_TRUE(r && r->ok()) << (r && !r->ok() ? r->error().message : "no result");
    dirs.insert((*r)->dir);
  }
  EXPECT_EQ(dirs.size(), static_cast<std::size_t>(kLaunchers));
  // The same --out twice: the second finds it taken.
  ASSERT_TRUE(createRunDir(std::filesystem::path("shared"), "x", 0).ok());
  EXPECT_FALSE(createRunDir(std::filesystem::path("shared"), "x", 0).ok());
}

TEST_F(RunFilesTest, OutMustBeNewOrEmpty) {
  EXPECT_TRUE(createRunDir(std::filesystem::path("fresh"), "x", 0).ok());
  std::filesystem::create_directories("empty");
  EXPECT_TRUE(createRunDir(std::filesystem::path("empty"), "x", 0).ok());
  std::ofstream("used.txt") << "x";
  const auto used = createRunDir(std::filesystem::path("fresh"), "x", 0);
  ASSERT_FALSE(used.ok());
  EXPECT_EQ(used.error().message, "flip_launch: --out fresh: exists and is not an empty directory");
}

TEST_F(RunFilesTest, ReadsOnlyCompleteJson) {
  EXPECT_FALSE(readJson("missing.json"));
  std::ofstream("partial.json") << "{\"sim_time_s\": 1";
  EXPECT_FALSE(readJson("partial.json"));
  ASSERT_TRUE(writeFileAtomically("whole.json", "{\"sim_time_s\": 1.5}").ok());
  EXPECT_EQ((*readJson("whole.json"))["sim_time_s"], 1.5);
}

TEST_F(RunFilesTest, StatusLineShowsProgressOrDiscovery) {
  EXPECT_EQ(statusLine(false, std::nullopt, 12.2, 45.0, 0), "discovering  wall 12 s");
  const nlohmann::json progress = {
      {"sim_time_s", 12.34}, {"real_time_factor", 0.981}, {"e_dist", 0.4123}, {"collisions", 2}};
  EXPECT_EQ(statusLine(true, progress, 15.0, 45.0, 1),
            "flying  sim 12.3/45 s  rtf 0.98  e_dist 0.412  collisions 2  wall 15 s  FAILED 1");
  EXPECT_EQ(statusLine(true, nlohmann::json::object(), 1.0, 45.0, 0),
            "flying  sim -/45 s  rtf -  e_dist -  collisions -  wall 1 s");
}

TEST_F(RunFilesTest, DescribesHowAProcessEnded) {
  ProcessRecord r;
  r.spec.name = "agent_004";
  r.state = ProcessState::kCrashed;
  r.signal = SIGSEGV;
  EXPECT_EQ(describeEnd(r), "agent_004 crashed: killed by signal 11 (SIGSEGV)");
  r.signal = 0;
  r.exit_code = 2;
  EXPECT_EQ(describeEnd(r), "agent_004 crashed: exit code 2");
  r.state = ProcessState::kKilled;
  EXPECT_EQ(describeEnd(r), "agent_004 did not stop within the grace period and was killed");
}

TEST_F(RunFilesTest, ProcessesJsonRecordsEveryProcess) {
  ProcessRecord world;
  world.spec.name = "world";
  world.pid = 100;
  world.state = ProcessState::kExited;
  world.exit_code = 0;
  ProcessRecord agent;
  agent.spec.name = "agent_000";
  agent.pid = 101;
  const auto json = processesJson(RunInfo{"smoke20", 12, 99, 98, "running", 0}, {world, agent});
  EXPECT_EQ(json["domain_id"], 12);
  EXPECT_EQ(json["pgid"], 99);
  ASSERT_EQ(json["processes"].size(), 2u);
  EXPECT_EQ(json["processes"][0]["state"], "exited");
  EXPECT_EQ(json["processes"][0]["exit_code"], 0);
  EXPECT_EQ(json["processes"][1]["state"], "running");
  EXPECT_TRUE(json["processes"][1]["exit_code"].is_null());
}

TEST_F(RunFilesTest, SummaryTableListsKnownKeysFirst) {
  const nlohmann::json summary = {
      {"zzz_extra", "yes"}, {"e_dist_mean", 0.12345}, {"agents", 20}, {"collisions_agent", 0}};
  EXPECT_EQ(summaryTable(summary),
            "  agents            20\n"
            "  collisions_agent  0\n"
            "  e_dist_mean       0.123\n"
            "  zzz_extra         \"yes\"\n");
}

TEST_F(RunFilesTest, WarnsWhenThePlansTookLongerThanTheirLead) {
  // 240 agents at 0.5 asked: 1527 ms a plan, 0.76 s of sim time against a 0.1 s lead.
  const std::string late =
      overloadWarning({{"t_plan_mean_ms", 1527.0}, {"real_time_factor", 0.5}}, 0.1);
  EXPECT_NE(late.find("1527 ms of wall time on average, 0.76 s of sim time"), std::string::npos)
      << late;
  EXPECT_EQ(late.back(), '\n');
  // 120 agents at real time: 76 ms, within the lead.
  EXPECT_EQ(overloadWarning({{"t_plan_mean_ms", 76.0}, {"real_time_factor", 1.0}}, 0.1), "");
  EXPECT_EQ(overloadWarning({{"t_plan_mean_ms", 500.0}}, 0.1), "");  // no factor: no verdict
  EXPECT_EQ(overloadWarning({{"t_plan_mean_ms", 500.0}, {"real_time_factor", 1.0}}, 0.0), "");
}

}  // namespace
}  // namespace flip::launch
