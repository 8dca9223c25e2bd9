#include "flip/report/scene.hpp"

#include "flip/report/base64.hpp"

namespace flip::report {

namespace {

std::size_t countOccupied(const octomap::OcTree& tree, unsigned depth, std::size_t stop_after) {
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(depth), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it) && ++n > stop_after) break;
  }
  return n;
}

}  // namespace

VoxelCloud occupiedVoxels(const octomap::OcTree& tree, std::size_t max_voxels) {
  VoxelCloud cloud;
  unsigned depth = tree.getTreeDepth();
  while (depth > 1 && countOccupied(tree, depth, max_voxels) > max_voxels) --depth;
  cloud.depth = static_cast<int>(depth);
  for (auto it = tree.begin_leafs(depth), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    if (cloud.count() >= max_voxels) break;
    const octomap::point3d c = it.getCoordinate();
    cloud.centers.insert(cloud.centers.end(), {c.x(), c.y(), c.z()});
    cloud.sizes.push_back(static_cast<float>(it.getSize()));
  }
  return cloud;
}

nlohmann::json obstaclesJson(const world::ObstacleSet& obstacles, const VoxelCloud* voxels) {
  nlohmann::json cylinders = nlohmann::json::array();
  for (const world::Cylinder& c : obstacles.cylinders) {
    cylinders.push_back({c.center.x(), c.center.y(), c.radius, c.z_min, c.z_max});
  }
  nlohmann::json rings = nlohmann::json::array();
  for (const world::Ring& r : obstacles.rings) {
    rings.push_back({r.center.x(), r.center.y(), r.center.z(), r.half_width, r.half_height,
                     r.tube_radius, r.yaw, r.tilt});
  }
  nlohmann::json boxes = nlohmann::json::array();
  for (const world::Aabb& b : obstacles.boxes) {
    boxes.push_back({b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()});
  }
  nlohmann::json voxel_json = nullptr;
  if (voxels != nullptr && voxels->count() > 0) {
    voxel_json = {{"count", voxels->count()},
                  {"depth", voxels->depth},
                  {"size", voxels->sizes.front()},
                  {"centers", encodeFloat32(voxels->centers)},
                  {"sizes", encodeFloat32(voxels->sizes)}};
  }
  return {{"cylinders", cylinders}, {"rings", rings}, {"boxes", boxes}, {"voxels", voxel_json}};
}

}  // namespace flip::report
