#include "flip/report/sweep_page.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flip_test/temp_dir.hpp"
#include "run_dir_fixture.hpp"

namespace flip::report {
namespace {

// 2 x 2 cells (loss by method) x 2 seeds. Cell 3's seed 2 failed, cell 2's seed 2 was interrupted
// (a directory, no record) and cell 1's seed 2 was not flown.
void writeSweep(const std::filesystem::path& dir) {
  nlohmann::json plan = nlohmann::json::array();
  std::string records;
  int cell = 0;
  for (const char* loss : {"0", "0.3"}) {
    for (const char* method : {"flip", "laplacian"}) {
      for (int seed : {1, 2}) {
        const std::string id = "00" + std::to_string(cell) + "-loss=" + loss + "_method=" + method +
                               "-s" + std::to_string(seed);
        plan.push_back(
            {{"id", id},
             {"cell", cell},
             {"label", std::string("loss=") + loss + " method=" + method},
             {"base", "/x/scenarios/smoke20.yaml"},
             {"seed", seed},
             {"set",
              {"world.clock.real_time_factor=4", std::string("network.default.loss=") + loss,
               std::string("planner.method=") + method, "seed=" + std::to_string(seed)}}});
        const bool failed = cell == 3 && seed == 2, interrupted = cell == 2 && seed == 2,
                   unflown = cell == 1 && seed == 2;
        if (unflown) continue;
        const auto run = dir / "runs" / id;
        testing::writeFile(run / "summary.json",
                           nlohmann::json({{"agents", 20},
                                           {"normal_agents", 20},
                                           {"agents_reached_goal", seed == 1 ? 20 : 10},
                                           {"collisions_agent", 0},
                                           {"collisions_obstacle", cell},
                                           {"e_dist_normal_mean", 0.1 * (cell + 1) * seed}})
                               .dump());
        if (interrupted) continue;
        records += nlohmann::json({{"id", id},
                                   {"status", failed ? "failed" : "ok"},
                                   {"exit_code", failed ? 1 : 0},
                                   {"wall_s", 10.0 * seed},
                                   {"reason", ""}})
                       .dump() +
                   "\n";
      }
      ++cell;
    }
  }
  testing::writeFile(dir / "plan.json", plan.dump(2));
  testing::writeFile(dir / "records.jsonl", records);
}

TEST(SweepPageTest, AxesAreTheSettingsThatDifferAndCellsAverageTheirOkRuns) {
  const flip_test::TempDir temp("sweep_page");
  writeSweep(temp / "sw");
  SweepPageOptions o;
  o.run_href = [](const std::string& id) { return "runs/" + id + ".html"; };
  const auto page = buildSweepPage(temp / "sw", o);
  ASSERT_TRUE(page) << page.error().message;
  const nlohmann::json& d = page->data;
  ASSERT_EQ(d["axes"].size(), 2u);  // not the fixed real-time factor, not the one base
  EXPECT_EQ(d["axes"][0]["key"], "network.default.loss");
  EXPECT_EQ(d["axes"][0]["numeric"], true);
  EXPECT_EQ(d["axes"][0]["values"], nlohmann::json({0, 0.3}));
  EXPECT_EQ(d["axes"][1]["key"], "planner.method");
  EXPECT_EQ(d["axes"][1]["label"], "method");
  EXPECT_EQ(d["axes"][1]["numeric"], false);
  EXPECT_EQ(d["measures"][2]["key"], "e_dist_normal_mean");
  EXPECT_EQ(d["measures"][2]["short"], "e_dist normal (m)");
  ASSERT_EQ(d["cells"].size(), 4u);
  const nlohmann::json& c0 = d["cells"][0];
  EXPECT_EQ(c0["ok"], 2);
  EXPECT_NEAR(c0["mean"]["e_dist_normal_mean"].get<double>(), 0.15, 1e-6);
  EXPECT_NEAR(c0["sd"]["e_dist_normal_mean"].get<double>(), std::sqrt(0.005), 1e-6);
  EXPECT_NEAR(c0["mean"]["goal_fraction"].get<double>(), 0.75, 1e-9);
  EXPECT_NEAR(c0["mean"]["wall_s"].get<double>(), 15.0, 1e-9);
  EXPECT_EQ(d["cells"][3]["ok"], 1);  // the failed run is left out of the mean
  EXPECT_EQ(d["cells"][3]["runs"], 2);
  EXPECT_EQ(d["cells"][3]["mean"]["collisions"], 3);
  EXPECT_EQ(d["cells"][3]["sd"]["collisions"], 0);
  EXPECT_EQ(d["cells"][2]["axes"]["planner.method"], "flip");
  ASSERT_EQ(d["runs"].size(), 8u);
  std::map<std::string, std::string> status;
  for (const auto& r : d["runs"]) status[r["id"]] = r["status"];
  EXPECT_EQ(status["003-loss=0.3_method=laplacian-s2"], "failed");
  EXPECT_EQ(status["002-loss=0.3_method=flip-s2"], "interrupted");
  EXPECT_EQ(status["001-loss=0_method=laplacian-s2"], "not flown");
  EXPECT_EQ(d["runs"][0]["href"], "runs/000-loss=0_method=flip-s1.html");
  EXPECT_TRUE(d["runs"][3]["href"].is_null());  // no directory, no page
  EXPECT_EQ(page->runs.size(), 8u);
  EXPECT_FALSE(page->runs[3].has_run_dir);
}

TEST(SweepPageTest, APlanThatIsNoListIsAnErrorNamingTheFile) {
  const flip_test::TempDir temp("sweep_page_bad");
  testing::writeFile(temp / "plan.json", "{\"id\": 1}");
  const auto page = buildSweepPage(temp.path(), {});
  ASSERT_FALSE(page);
  EXPECT_NE(page.error().message.find("plan.json: not a list of runs"), std::string::npos);
}

TEST(SweepPageTest, DerivedMeasures) {
  const nlohmann::json s = {{"normal_agents", 4},
                            {"agents_reached_goal", 3},
                            {"collisions_agent", 1},
                            {"collisions_obstacle", 2}};
  EXPECT_EQ(measureValue("goal_fraction", s, 0.0), 0.75);
  EXPECT_EQ(measureValue("collisions", s, 0.0), 3.0);
  EXPECT_EQ(measureValue("wall_s", s, 12.0), 12.0);
  EXPECT_TRUE(std::isnan(measureValue("t_plan_mean_ms", s, 0.0)));
}

}  // namespace
}  // namespace flip::report
