// The per-host distance field cache: one build, the others map the file; keys; bad files.
#include "flip/agent/esdf_cache.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <thread>
#include <vector>

#include "column_map.hpp"
#include "flip/agent/obstacle_field.hpp"
#include "flip_test/temp_dir.hpp"

namespace flip::agent {
namespace {

protocol::ObstacleMap mapWithAColumn(double x0) { return testing::mapWithAColumn(x0, 2.0, 3.0); }

double distanceAt(const world::EsdfMap& field, const Eigen::Vector3d& p) {
  return field.distance(p, nullptr);
}

TEST(EsdfCache, OneProcessBuildsAndTheOthersMapItsFileWithTheSameValues) {
  flip_test::TempDir dir("esdf_cache");
  const protocol::ObstacleMap map = mapWithAColumn(0.0);
  auto first = cachedObstacleField(map, dir.path());
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_TRUE(first->built_here);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / (esdfCacheName(map) + ".bin")));
  // Agents of a host asking at once: none builds again.
  std::vector<std::thread> agents;
  std::vector<std::unique_ptr<world::EsdfMap>> fields(4);
  std::vector<int> built_here(fields.size(), -1);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    agents.emplace_back([&, i] {
      Result<CachedField> got = cachedObstacleField(map, dir.path());
      if (!got) return;
      built_here[i] = got->built_here ? 1 : 0;
      fields[i] = std::move(got->field);
    });
  }
  for (auto& a : agents) a.join();
  auto own = buildObstacleField(map);
  ASSERT_TRUE(own.ok());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    ASSERT_NE(fields[i], nullptr) << i;
    EXPECT_EQ(built_here[i], 0) << i;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, 0.0, 1.0), Eigen::Vector3d(-2, 1, 0.3)}) {
      EXPECT_EQ(distanceAt(*fields[i], p), distanceAt(**own, p));
    }
  }
}

TEST(EsdfCache, AnotherMapIsAnotherFile) {
  const protocol::ObstacleMap a = mapWithAColumn(0.0);
  const protocol::ObstacleMap b = mapWithAColumn(1.0);
  EXPECT_NE(esdfCacheName(a), esdfCacheName(b));
  protocol::ObstacleMap wider = a;
  wider.bounds_max.x() = 5.0;  // the same bytes on another grid
  EXPECT_NE(esdfCacheName(a), esdfCacheName(wider));
  EXPECT_EQ(esdfCacheName(a), esdfCacheName(mapWithAColumn(0.0)));
}

TEST(EsdfCache, ACorruptFileIsReplacedByAFreshBuild) {
  flip_test::TempDir dir("esdf_cache");
  const protocol::ObstacleMap map = mapWithAColumn(0.0);
  std::ofstream(dir.path() / (esdfCacheName(map) + ".bin")) << "not a field";
  auto got = cachedObstacleField(map, dir.path());
  ASSERT_TRUE(got.ok()) << got.error().message;
  EXPECT_TRUE(got->built_here);
  auto again = cachedObstacleField(map, dir.path());
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->built_here);
}

TEST(EsdfCache, AnUnwritableDirectoryStillGivesAField) {
  const protocol::ObstacleMap map = mapWithAColumn(0.0);
  auto got = cachedObstacleField(map, "/nonexistent/flip-esdf-dir");
  ASSERT_TRUE(got.ok()) << got.error().message;
  EXPECT_TRUE(got->built_here);
  EXPECT_GT(got->field->memoryBytes(), 0u);
}

}  // namespace
}  // namespace flip::agent
