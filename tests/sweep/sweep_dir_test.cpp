// The sweep directory: a new sweep needs an empty directory, --resume needs the same plan and reads
// the records back (the last record of a run wins, a torn line is skipped), and a run's leftovers
// are moved aside, not deleted.
#include <gtest/gtest.h>

#include "flip/sweep/sweep_dir.hpp"
#include "flip_test/temp_dir.hpp"

#include <fstream>

namespace flip::sweep {
namespace {

namespace fs = std::filesystem;

std::vector<scenario::SweepRun> twoRuns(const std::string& second_value = "0.3") {
  std::vector<scenario::SweepRun> runs(2);
  runs[0].id = "000-loss=0-s1";
  runs[0].base = "/b.yaml";
  runs[0].settings = {{"network.default.loss", "0", "axes.network.default.loss[0]"}};
  runs[0].seed = 1;
  runs[1] = runs[0];
  runs[1].id = "001-loss=0.3-s1";
  runs[1].cell = 1;
  runs[1].settings[0].value = second_value;
  return runs;
}

TEST(SweepDirTest, CreatesAndResumesTheSameSweepOnly) {
  flip_test::TempDir tmp("sweep_dir");
  std::ofstream(tmp.path() / "s.yaml") << "base: b.yaml\n";
  const fs::path dir = tmp.path() / "out";
  auto created = SweepDir::create(dir, tmp.path() / "s.yaml", twoRuns());
  ASSERT_TRUE(created.ok()) << created.error().message;
  EXPECT_TRUE(fs::exists(dir / "plan.json"));
  EXPECT_TRUE(fs::exists(dir / "sweep.yaml"));
  ASSERT_TRUE(created->record({"000-loss=0-s1", RunStatus::kFailed, 1, 2.0, "x"}).ok());
  ASSERT_TRUE(created->record({"000-loss=0-s1", RunStatus::kOk, 0, 3.0, ""}).ok());
  std::ofstream(dir / "records.jsonl", std::ios::app) << "{\"id\": \"001-loss=0.3-s1\", \"sta";

  EXPECT_FALSE(SweepDir::create(dir, tmp.path() / "s.yaml", twoRuns()).ok());  // not empty
  const auto other = SweepDir::resume(dir, twoRuns("0.5"));
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.error().message.find("holds another sweep (run 1 was 001-loss=0.3-s1 and is now "
                                       "001-loss=0.3-s1 with other settings)"),
            std::string::npos)
      << other.error().message;
  EXPECT_FALSE(SweepDir::resume(tmp.path(), twoRuns()).ok());  // no plan.json

  const auto resumed = SweepDir::resume(dir, twoRuns());
  ASSERT_TRUE(resumed.ok()) << resumed.error().message;
  ASSERT_EQ(resumed->records().size(), 1u);
  EXPECT_EQ(resumed->records().at("000-loss=0-s1").status, RunStatus::kOk);
  EXPECT_DOUBLE_EQ(resumed->records().at("000-loss=0-s1").wall_s, 3.0);
}

TEST(SweepDirTest, ARunsLeftoversAreMovedAside) {
  flip_test::TempDir tmp("sweep_dir");
  std::ofstream(tmp.path() / "s.yaml") << "base: b.yaml\n";
  auto dir = SweepDir::create(tmp.path() / "out", tmp.path() / "s.yaml", twoRuns());
  ASSERT_TRUE(dir.ok());
  const std::string id = "001-loss=0.3-s1";
  fs::create_directories(dir->runDir(id));
  std::ofstream(dir->runDir(id) / "metrics.csv") << "t\n";
  std::ofstream(dir->runLog(id)) << "log\n";
  ASSERT_TRUE(dir->clearRun(id).ok());
  EXPECT_FALSE(fs::exists(dir->runDir(id)));
  EXPECT_TRUE(fs::exists(dir->dir() / "runs" / (id + ".aborted") / "run" / "metrics.csv"));
  EXPECT_TRUE(fs::exists(dir->dir() / "runs" / (id + ".aborted") / "launch.log"));
  EXPECT_TRUE(dir->clearRun("000-loss=0-s1").ok());  // nothing there: nothing to do
}

}  // namespace
}  // namespace flip::sweep
