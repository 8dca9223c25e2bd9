// flip_sweep end to end with a stand-in flip_launch (fake_launch.cpp): every outcome is recorded
// and the sweep goes on, the watchdog ends a flight that outlives its timeout, Ctrl-C leaves no
// process behind and --resume flies exactly the runs without a record, a changed sweep file is
// refused by --resume, and a bad sweep file starts nothing.
#include <gtest/gtest.h>

#include "flip/scenario/sweep.hpp"
#include "flip/sweep/sweep_check.hpp"
#include "flip/sweep/sweep_dir.hpp"
#include "flip/sweep/sweep_runner.hpp"
#include "flip_test/child_process.hpp"
#include "flip_test/temp_dir.hpp"
#include "flip_test/text_file.hpp"

#include <csignal>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

namespace flip::sweep {
namespace {

namespace fs = std::filesystem;
using flip::testing::ChildProcess;
using flip_test::lines;
using flip_test::slurp;
using namespace std::chrono_literals;

bool alive(pid_t pid) { return ::kill(pid, 0) == 0; }

pid_t fakePid(const fs::path& run) {
  std::ifstream in(run / "fake.pid");
  pid_t pid = -1;
  in >> pid;
  return pid;
}

class SweepRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // High enough that a cube of any count the fake acts on starts above the ground.
    std::ofstream(tmp_.path() / "base.yaml")
        << "name: base\nagents: {count: 1, start_center: [0, 0, 20], goal_center: [30, 0, 20]}\n"
           "duration_s: 5\n";
  }
  fs::path sweepFile(const std::string& name, const std::string& counts, const std::string& seeds,
                     int jobs = 1) {
    fs::path file = tmp_.path() / (name + ".yaml");
    std::ofstream(file) << "name: " << name
                        << "\nbase: base.yaml\naxes:\n  agents.count: " << counts
                        << "\nseeds: " << seeds << "\njobs: " << jobs << "\n";
    return file;
  }
  ChildProcess sweep(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> argv = {FLIP_SWEEP_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--launch-bin", FLIP_FAKE_LAUNCH_BIN});
    return ChildProcess(argv, tmp_.path() / log);
  }
  flip_test::TempDir tmp_{"sweep_runner"};
};

TEST_F(SweepRunnerTest, RecordsEveryOutcomeAndGoesOn) {
  const fs::path out = tmp_.path() / "out";
  ChildProcess p =
      sweep({sweepFile("outcomes", "[1, 2, 3, 5]", "[1, 2]", 2).string(), "--out", out.string()},
            "outcomes.log");
  const auto status = p.waitExit(60s);
  ASSERT_TRUE(status) << slurp(tmp_.path() / "outcomes.log");
  EXPECT_EQ(status->code, 1) << slurp(tmp_.path() / "outcomes.log");  // some runs failed
  const std::vector<std::string> csv = lines(out / "results.csv");
  ASSERT_EQ(csv.size(), 9u);
  EXPECT_EQ(csv[0].rfind("id,cell,label,base,seed,status,exit_code,wall_s,reason,agents.count,", 0),
            0u);
  EXPECT_EQ(csv[1].rfind("000-count=1-s1,0,count=1,base,1,ok,0,", 0), 0u) << csv[1];
  EXPECT_NE(csv[3].find(",failed,1,"), std::string::npos) << csv[3];
  EXPECT_NE(csv[5].find(",timed_out,3,"), std::string::npos) << csv[5];
  EXPECT_NE(csv[7].find(",failed,0,"), std::string::npos) << csv[7];
  EXPECT_NE(csv[7].find(",no summary.json,"), std::string::npos) << csv[7];
  // Seeds 1 and 2 of the fake give e_dist 0.1 and 0.2, goal 1/2 and 2/2.
  const std::string md = slurp(out / "results.md");
  EXPECT_NE(md.find("| 0 | count=1 | 2/2 | 0.75 ± 0.35 | 0.5 ± 0.7 | 0.150 ± 0.071 | 2.50 ± 0.00 | "
                    "15 ± 7 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1 | count=2 | 0/2 (2 failed) | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("8 of 8 runs done"), std::string::npos);
  // The runs got the overrides in order and their own directories.
  const std::vector<std::string> args = lines(out / "runs" / "000-count=1-s2" / "args.txt");
  const std::vector<std::string> expected = {"run",    (tmp_.path() / "base.yaml").string(),
                                             "--set",  "agents.count=1",
                                             "--set",  "seed=2",
                                             "--out",  (out / "runs" / "000-count=1-s2").string(),
                                             "--quiet"};
  EXPECT_EQ(args, expected);
  EXPECT_EQ(lines(out / "records.jsonl").size(), 8u);
}

TEST_F(SweepRunnerTest, TheWatchdogEndsAFlightThatOutlivesItsTimeout) {
  const fs::path file = sweepFile("hang", "[4]", "[1]");
  auto spec = scenario::loadSweep(file, "");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  std::vector<scenario::SweepRun> runs = scenario::expandSweep(*spec);
  ASSERT_TRUE(checkRuns(runs, file.string()).ok());
  auto dir = SweepDir::create(tmp_.path() / "out", file, runs);
  ASSERT_TRUE(dir.ok()) << dir.error().message;
  RunnerParams params;
  params.launch_bin = FLIP_FAKE_LAUNCH_BIN;
  params.timeout_s = 0.5;
  params.watchdog_margin_s = 0.5;
  params.stop_grace_s = 1.0;  // the fake ignores SIGTERM: SIGKILL after this
  std::ostringstream log;
  const RunnerReport report = runSweep(*dir, runs, params, log);
  EXPECT_EQ(report.failed, 1);
  EXPECT_EQ(report.remaining, 0);
  ASSERT_EQ(dir->records().size(), 1u);
  EXPECT_EQ(dir->records().begin()->second.status, RunStatus::kTimedOut);
  const pid_t pid = fakePid(dir->runDir(runs[0].id));
  ASSERT_GT(pid, 0);
  EXPECT_FALSE(alive(pid));
  EXPECT_NE(log.str().find("ran past its timeout"), std::string::npos) << log.str();
}

TEST_F(SweepRunnerTest, AnInterruptedSweepLeavesNoProcessAndResumesWhereItStopped) {
  const fs::path out = tmp_.path() / "out";
  // Run 0 ends at once; run 1 sleeps 5 s and is interrupted.
  const fs::path file = sweepFile("interrupted", "[1, 50]", "[1]");
  {
    ChildProcess p = sweep({file.string(), "--out", out.string()}, "first.log");
    const fs::path second = out / "runs" / "001-count=50-s1" / "fake.pid";
    for (int i = 0; i < 200 && !fs::exists(second); ++i) std::this_thread::sleep_for(50ms);
    ASSERT_TRUE(fs::exists(second)) << slurp(tmp_.path() / "first.log");
    std::this_thread::sleep_for(200ms);
    ::kill(p.pid(), SIGINT);
    const auto status = p.waitExit(30s);
    ASSERT_TRUE(status);
    EXPECT_EQ(status->code, 128 + SIGINT) << slurp(tmp_.path() / "first.log");
    EXPECT_FALSE(alive(fakePid(out / "runs" / "001-count=50-s1")));
  }
  ASSERT_EQ(lines(out / "records.jsonl").size(), 1u);  // the interrupted run has no record
  EXPECT_NE(slurp(out / "results.md").find("1 of 2 runs done"), std::string::npos);

  // Without --resume the directory is refused; with it only run 1 flies.
  {
    ChildProcess again = sweep({file.string(), "--out", out.string()}, "again.log");
    EXPECT_EQ(again.waitExit(30s)->code, 2);
  }
  {
    ChildProcess p = sweep({file.string(), "--out", out.string(), "--resume"}, "resume.log");
    const auto status = p.waitExit(60s);
    ASSERT_TRUE(status);
    EXPECT_EQ(status->code, 0) << slurp(tmp_.path() / "resume.log");
  }
  EXPECT_NE(slurp(tmp_.path() / "resume.log").find("1 already recorded, 1 to fly"),
            std::string::npos)
      << slurp(tmp_.path() / "resume.log");
  EXPECT_EQ(lines(out / "records.jsonl").size(), 2u);
  EXPECT_TRUE(fs::exists(out / "runs" / "001-count=50-s1.aborted" / "run" / "fake.pid"));
  EXPECT_NE(slurp(out / "results.md").find("2 of 2 runs done"), std::string::npos);

  // A changed sweep file is another sweep.
  sweepFile("interrupted", "[1, 60]", "[1]");
  ChildProcess changed = sweep({file.string(), "--out", out.string(), "--resume"}, "changed.log");
  EXPECT_EQ(changed.waitExit(30s)->code, 2);
  EXPECT_NE(slurp(tmp_.path() / "changed.log").find("holds another sweep"), std::string::npos);
}

TEST_F(SweepRunnerTest, OnlyFliesTheMatchingRuns) {
  const fs::path out = tmp_.path() / "out";
  ChildProcess p = sweep({sweepFile("only", "[1, 2]", "[1, 2]").string(), "--out", out.string(),
                          "--only", "^000-.*-s2$"},
                         "only.log");
  const auto status = p.waitExit(30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 0) << slurp(tmp_.path() / "only.log");  // the crashing cell never ran
  EXPECT_EQ(lines(out / "records.jsonl").size(), 1u);
  EXPECT_TRUE(fs::exists(out / "runs" / "000-count=1-s2" / "summary.json"));
  EXPECT_NE(slurp(out / "results.md").find("1 of 4 runs done"), std::string::npos);
  ChildProcess bad = sweep({sweepFile("only", "[1, 2]", "[1, 2]").string(), "--out",
                            (tmp_.path() / "out2").string(), "--only", "(unclosed"},
                           "bad_only.log");
  EXPECT_EQ(bad.waitExit(30s)->code, 2);
  EXPECT_FALSE(fs::exists(tmp_.path() / "out2"));
}

TEST_F(SweepRunnerTest, ABadSweepFileStartsNothing) {
  const fs::path file = tmp_.path() / "bad.yaml";
  std::ofstream(file) << "base: base.yaml\naxes: {agents.count: [0, 2]}\nseeds: [1]\n";
  ChildProcess p = sweep({file.string(), "--out", (tmp_.path() / "out").string()}, "bad.log");
  EXPECT_EQ(p.waitExit(30s)->code, 2);
  EXPECT_NE(slurp(tmp_.path() / "bad.log")
                .find(file.string() + ": axes.agents.count[0]: agents.count: expected an integer"),
            std::string::npos)
      << slurp(tmp_.path() / "bad.log");
  EXPECT_FALSE(fs::exists(tmp_.path() / "out"));
  ChildProcess check =
      sweep({sweepFile("fine", "[1, 2]", "[1, 2]").string(), "--check"}, "check.log");
  EXPECT_EQ(check.waitExit(30s)->code, 0);
  EXPECT_NE(slurp(tmp_.path() / "check.log").find("4 runs"), std::string::npos);
}

}  // namespace
}  // namespace flip::sweep
