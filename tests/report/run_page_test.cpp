#include "flip/report/run_page.hpp"

#include "flip/world/map_io.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"
#include "run_dir_fixture.hpp"

namespace flip::report {
namespace {

TEST(RunPageTest, ARunDirectoryBecomesTheRunPageData) {
  const flip_test::TempDir temp("run_page");
  const auto run = temp / "000-smoke20-s1";
  testing::writeRunDir(run);
  const auto page = buildRunPage(run, {});
  ASSERT_TRUE(page) << page.error().message;
  EXPECT_TRUE(page->warnings.empty()) << page->warnings.front();
  EXPECT_EQ(page->id, "000-smoke20-s1");
  EXPECT_EQ(page->title, "smoke20");
  const nlohmann::json& d = page->data;
  EXPECT_EQ(d["kind"], "run");
  EXPECT_EQ(d["summary"]["collisions_agent"], 1);
  EXPECT_EQ(d["info"]["agents"], 8);
  EXPECT_DOUBLE_EQ(d["info"]["collision_distance_m"].get<double>(), 0.3);
  EXPECT_EQ(d["series"]["t"].size(), 3u);
  EXPECT_EQ(d["series"]["min_agent_distance_m"][2], 0.25);
  EXPECT_EQ(d["series"]["colliding_agents"][2], 2);
  // Two replans (the pre-start line is not one); 4.5 ms in bucket 0, 6.5 ms in bucket 0 too.
  EXPECT_EQ(d["planning"]["replans"][0], 2);
  EXPECT_EQ(d["planning"]["max_ms"][0], 6.5);
  EXPECT_EQ(d["network"]["dropped"].back(), 3);
  EXPECT_EQ(d["network"]["rejected"].back(), 1);
  ASSERT_EQ(d["events"].size(), 1u);
  EXPECT_EQ(d["events"][0]["class"], "collision");
  EXPECT_EQ(d["agents"]["rows"].size(), 2u);
  const nlohmann::json& r = d["replay"];
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["frames"], 3);
  EXPECT_EQ(r["agents"], 8);
  EXPECT_EQ(r["positions"].get<std::string>().size(), (3u * 8 * 3 * 4 + 2) / 3 * 4);
  EXPECT_EQ(r["collisions"][0]["agents"], nlohmann::json({3, 5}));
  EXPECT_EQ(r["collisions"][0]["position"], nlohmann::json({1.8, 1.8, 1.0}));
  EXPECT_EQ(r["obstacles"]["cylinders"].size(), 10u);  // smoke20's forest, regenerated
  EXPECT_TRUE(r["obstacles"]["voxels"].is_null());
  EXPECT_GE(r["bounds"]["max"][0].get<double>(), 22.0);
}

TEST(RunPageTest, MissingFilesLeaveTheirSectionEmptyWithAWarning) {
  const flip_test::TempDir temp("run_page_partial");
  const auto run = temp / "crashed";
  testing::writeRunDir(run, false);
  std::filesystem::remove(run / "positions.csv");
  std::filesystem::remove(run / "agents.csv");
  const auto page = buildRunPage(run, {});
  ASSERT_TRUE(page) << page.error().message;
  EXPECT_TRUE(page->data["replay"].is_null());
  EXPECT_TRUE(page->data["agents"].is_null());
  EXPECT_EQ(page->title, "crashed");
  std::string all;
  for (const std::string& w : page->warnings) all += w + "\n";
  EXPECT_NE(all.find("scenario.yaml"), std::string::npos) << all;
  EXPECT_NE(all.find("positions.csv"), std::string::npos) << all;
  EXPECT_NE(all.find("agents.csv"), std::string::npos) << all;
}

TEST(RunPageTest, WithoutTheReplayThereAreNoPositions) {
  const flip_test::TempDir temp("run_page_noreplay");
  testing::writeRunDir(temp / "r");
  RunPageOptions o;
  o.replay = false;
  const auto page = buildRunPage(temp / "r", o);
  ASSERT_TRUE(page);
  EXPECT_TRUE(page->data["replay"].is_null());
}

TEST(RunPageTest, AnOctomapMapIsDrawnAsItsOccupiedVoxels) {
  const flip_test::TempDir temp("run_page_octomap");
  const auto run = temp / "r";
  testing::writeRunDir(run);
  world::ObstacleSet wall;
  wall.boxes.push_back({Eigen::Vector3d(10, -3, 0), Eigen::Vector3d(11, 3, 4)});
  const auto tree =
      world::rasterize(wall, 0.2, {Eigen::Vector3d(-5, -8, 0), Eigen::Vector3d(35, 8, 6)});
  ASSERT_TRUE(world::saveOctree(*tree, (temp / "wall.bt").string()));
  auto s = scenario::loadScenario(run / "scenario.yaml");
  ASSERT_TRUE(s) << s.error().message;
  s->world.map.kind = scenario::MapKind::kOctomap;
  s->world.map.octomap_file = (temp / "wall.bt").string();
  testing::writeFile(run / "scenario.yaml", scenario::toYaml(*s));
  const auto page = buildRunPage(run, {});
  ASSERT_TRUE(page) << page.error().message;
  const nlohmann::json& o = page->data["replay"]["obstacles"];
  EXPECT_TRUE(o["cylinders"].empty());
  ASSERT_TRUE(o["voxels"].is_object());
  EXPECT_GT(o["voxels"]["count"].get<int>(), 10);
  EXPECT_NE(page->data["info"]["map"].get<std::string>().find("wall.bt"), std::string::npos);
}

TEST(RunPageTest, ADirectoryThatIsNoRunIsAnError) {
  const flip_test::TempDir temp("run_page_none");
  const auto page = buildRunPage(temp.path(), {});
  ASSERT_FALSE(page);
  EXPECT_NE(page.error().message.find("not a run directory"), std::string::npos);
}

}  // namespace
}  // namespace flip::report
