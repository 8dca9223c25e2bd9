// Tests of OctoMap .bt files and byte strings: round trips and clear errors on bad input.
#include "flip/world/map_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include "flip_test/temp_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <tuple>

#include "flip/world/forest.hpp"

namespace flip::world {
namespace {

using LeafSet = std::set<std::tuple<float, float, float, double>>;

LeafSet occupiedLeaves(const octomap::OcTree& tree) {
  LeafSet leaves;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) leaves.emplace(it.getX(), it.getY(), it.getZ(), it.getSize());
  }
  return leaves;
}

std::shared_ptr<octomap::OcTree> sampleTree() {
  ForestParams p;
  p.region = Aabb{Eigen::Vector3d(-4.0, -3.0, 0.0), Eigen::Vector3d(4.0, 3.0, 2.0)};
  p.cylinder_count = 10;
  p.ring_count = 2;
  p.seed = 21;
  return generateForest(p).tree;
}

class MapIoTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return temp_.file(name); }
  void writeText(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }

  flip_test::TempDir temp_{"map_io"};
};

TEST_F(MapIoTest, BtFileRoundTripKeepsOccupancy) {
  const auto tree = sampleTree();
  ASSERT_NE(tree, nullptr);
  ASSERT_TRUE(saveOctree(*tree, path("forest.bt")).ok());
  const auto loaded = loadOctree(path("forest.bt"));
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_DOUBLE_EQ((*loaded)->getResolution(), tree->getResolution());
  const LeafSet original = occupiedLeaves(*tree);
  EXPECT_GT(original.size(), 100u);
  EXPECT_EQ(occupiedLeaves(**loaded), original);
}

TEST_F(MapIoTest, BytesRoundTripKeepsOccupancy) {
  const auto tree = sampleTree();
  const std::string bytes = serializeOctree(*tree);
  const auto parsed = deserializeOctree(bytes, "map message");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(occupiedLeaves(**parsed), occupiedLeaves(*tree));
  EXPECT_EQ(serializeOctree(**parsed), bytes);
}

TEST_F(MapIoTest, MissingFileIsAnErrorNamingThePath) {
  const auto loaded = loadOctree(path("nope.bt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("nope.bt"), std::string::npos);
  EXPECT_NE(loaded.error().message.find("cannot open"), std::string::npos);
}

TEST_F(MapIoTest, TextFileIsAnError) {
  writeText("map.bt", "this is not an octree\n1 2 3\n");
  const auto loaded = loadOctree(path("map.bt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("not an OctoMap binary"), std::string::npos);
}

TEST_F(MapIoTest, EmptyFileIsAnError) {
  writeText("empty.bt", "");
  const auto loaded = loadOctree(path("empty.bt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("empty"), std::string::npos);
}

TEST_F(MapIoTest, CountsTheNodesOfTheBodyWithoutBuildingIt) {
  const auto tree = sampleTree();
  const auto counted = countOctreeNodes(serializeOctree(*tree), kMaxOctreeNodes);
  ASSERT_TRUE(counted.ok()) << counted.error().message;
  EXPECT_EQ(*counted, tree->size());
  const octomap::OcTree empty(0.1);
  const std::string empty_bytes = serializeOctree(empty);
  EXPECT_EQ(countOctreeNodes(empty_bytes, kMaxOctreeNodes).value(), 0u);
  EXPECT_TRUE(deserializeOctree(empty_bytes, "empty map").ok());
}

TEST_F(MapIoTest, AForgedTreeOfTooManyNodesIsRefusedBeforeItIsBuilt) {
  // Every child of every record is an inner node: 8 more nodes per 2 bytes.
  std::string forged = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n";
  forged.append(std::size_t{1} << 20, '\xff');
  const auto small_cap = deserializeOctree(forged, "map message", 1000);
  ASSERT_FALSE(small_cap.ok());
  EXPECT_EQ(small_cap.error().message, "map message: the tree has more than 1000 nodes");
  // Under the default cap the same bytes are a body that never ends.
  const auto default_cap = deserializeOctree(forged, "map message");
  ASSERT_FALSE(default_cap.ok());
  EXPECT_EQ(default_cap.error().message, "map message: truncated OctoMap body");
}

TEST_F(MapIoTest, TruncatedBytesAreAnError) {
  const std::string bytes = serializeOctree(*sampleTree());
  const auto parsed =
      deserializeOctree(std::string_view(bytes).substr(0, bytes.size() / 2), "map message");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().message.rfind("map message: ", 0), 0u);
}

TEST_F(MapIoTest, HeaderWithoutBodyIsAnError) {
  const auto parsed =
      deserializeOctree("# Octomap OcTree binary file\nid OcTree\nsize 5\nres 0.1\ndata\n", "test");
  EXPECT_FALSE(parsed.ok());
}

}  // namespace
}  // namespace flip::world
