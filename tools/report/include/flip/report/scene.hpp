// What the replay draws besides the agents: the run's obstacles as shapes (a forest's cylinders,
// rings and boxes) or, for an OctoMap map, its occupied voxels thinned to a count the page can
// draw smoothly (coarser octree levels until they fit).
#pragma once

#include "flip/world/forest.hpp"

#include <octomap/OcTree.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <vector>

namespace flip::report {

struct VoxelCloud {
  int depth = 0;               // the octree level drawn (16 = the leaves)
  std::vector<float> centers;  // x, y, z per voxel
  std::vector<float> sizes;    // edge length per voxel (pruned nodes are larger)
  std::size_t count() const { return sizes.size(); }
};

// 40 thousand instanced boxes keep a software-rendered page above 20 frames per second.
inline constexpr std::size_t kMaxReplayVoxels = 40000;

// The occupied nodes at the deepest level whose count is at most max_voxels.
VoxelCloud occupiedVoxels(const octomap::OcTree& tree, std::size_t max_voxels = kMaxReplayVoxels);

// The report's "obstacles" object: cylinders [cx, cy, r, z_min, z_max], rings [cx, cy, cz,
// half_width, half_height, tube_r, yaw, tilt], boxes [min xyz, max xyz] and voxels (null when
// `voxels` is null or empty).
nlohmann::json obstaclesJson(const world::ObstacleSet& obstacles, const VoxelCloud* voxels);

}  // namespace flip::report
