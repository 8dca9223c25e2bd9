// The sweep's tables: every run a CSV row with its settings and summary fields (missing ones
// empty, text quoted), per cell the mean and sample standard deviation over its completed runs.
#include <gtest/gtest.h>

#include "flip/sweep/results.hpp"

#include <cmath>

namespace flip::sweep {
namespace {

scenario::SweepRun run(const std::string& id, int cell, std::uint64_t seed,
                       const std::string& loss) {
  scenario::SweepRun r;
  r.id = id;
  r.cell = cell;
  r.seed = seed;
  r.label = "loss=" + loss;
  r.base_label = "smoke20";
  r.settings = {{"network.default.loss", loss, "axes.network.default.loss[0]"}};
  return r;
}

TEST(SweepResultsTest, SpreadIsTheMeanAndTheSampleStandardDeviation) {
  const Spread s = spreadOf({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(spreadOf({4.0}).sd, 0.0);
  EXPECT_TRUE(std::isnan(spreadOf({}).mean));
}

TEST(SweepResultsTest, TheCsvHasARowPerRunWithSettingsAndEverySummaryField) {
  const scenario::SweepRun a = run("000-loss=0-s1", 0, 1, "0");
  const scenario::SweepRun b = run("001-loss=0.3-s1", 1, 1, "0.3");
  const scenario::SweepRun c = run("002-loss=0.5-s1", 2, 1, "0.5");
  const RunRecord ra{"000-loss=0-s1", RunStatus::kOk, 0, 21.04, ""};
  const RunRecord rb{"001-loss=0.3-s1", RunStatus::kFailed, 1, 3.0, "crashed, see \"x\""};
  const std::vector<RunResult> results = {
      {&a, &ra, nlohmann::json{{"agents", 20}, {"e_dist_normal_mean", 0.10734}, {"x", nullptr}}},
      {&b, &rb, std::nullopt},
      {&c, nullptr, std::nullopt}};
  EXPECT_EQ(resultsCsv(results),
            "id,cell,label,base,seed,status,exit_code,wall_s,reason,network.default.loss,agents,"
            "e_dist_normal_mean,x\n"
            "000-loss=0-s1,0,loss=0,smoke20,1,ok,0,21.0,,0,20,0.10734,\n"
            "001-loss=0.3-s1,1,loss=0.3,smoke20,1,failed,1,3.0,\"crashed, see \"\"x\"\"\",0.3,,,\n"
            "002-loss=0.5-s1,2,loss=0.5,smoke20,1,not_run,,,,0.5,,,\n");
}

TEST(SweepResultsTest, TheMarkdownSummarisesEachCellOverItsCompletedRuns) {
  const scenario::SweepRun a1 = run("000-s1", 0, 1, "0");
  const scenario::SweepRun a2 = run("000-s2", 0, 2, "0");
  const scenario::SweepRun a3 = run("000-s3", 0, 3, "0");
  const RunRecord r1{"000-s1", RunStatus::kOk, 0, 20.0, ""};
  const RunRecord r2{"000-s2", RunStatus::kOk, 0, 30.0, ""};
  const RunRecord r3{"000-s3", RunStatus::kTimedOut, 3, 400.0, "timeout"};
  auto summary = [](int reached, int collisions, double e, double t, int dropped) {
    return nlohmann::json{{"normal_agents", 20},         {"agents_reached_goal", reached},
                          {"collisions_obstacle", 0},    {"collisions_agent", collisions},
                          {"e_dist_normal_mean", e},     {"t_plan_mean_ms", t},
                          {"messages_dropped", dropped}, {"real_time_factor", 1.0}};
  };
  ReportHeader h;
  h.name = "grid";
  h.done = 3;
  h.total = 3;
  h.wall_s = 450.0;
  const std::string md =
      resultsMarkdown(h, {{&a1, &r1, summary(20, 0, 0.1, 2.0, 100)},
                          {&a2, &r2, summary(18, 2, 0.3, 4.0, 300)},
                          {&a3, &r3, summary(0, 9, 9.0, 9.0, 9)}});  // timed out: not averaged
  EXPECT_NE(md.find("# Sweep grid"), std::string::npos);
  EXPECT_NE(md.find("3 of 3 runs done in 7.5 min"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0 | loss=0 | 2/3 (1 failed) | 0.95 ± 0.07 | 1.0 ± 1.4 | 0.200 ± 0.141 | "
                    "3.00 ± 1.41 | 200 ± 141 | 1.00 ± 0.00 | 25.0 ± 7.1 |"),
            std::string::npos)
      << md;
}

}  // namespace
}  // namespace flip::sweep
