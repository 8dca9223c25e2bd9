// A test map: one 0.6 m wide column of 0.1 m OctoMap leaves at (x0, 0), from the ground to
// `height_m`, in bounds of +-half_m in x and y and 0..height_m in z, as the world would send it.
#pragma once

#include <octomap/OcTree.h>

#include <sstream>
#include <string>

#include "flip/protocol/messages.hpp"

namespace flip::agent::testing {

inline protocol::ObstacleMap mapWithAColumn(double x0, double height_m, double half_m) {
  octomap::OcTree tree(0.1);
  for (double z = 0.05; z < height_m; z += 0.1) {
    for (double x = x0 - 0.25; x <= x0 + 0.25; x += 0.1) {
      for (double y = -0.25; y <= 0.25; y += 0.1) tree.updateNode(octomap::point3d(x, y, z), true);
    }
  }
  std::ostringstream bytes;
  tree.writeBinary(bytes);
  const std::string b = bytes.str();
  protocol::ObstacleMap map;
  map.resolution = 0.1;
  map.bounds_min = Eigen::Vector3d(-half_m, -half_m, 0);
  map.bounds_max = Eigen::Vector3d(half_m, half_m, height_m);
  map.octomap_binary.assign(b.begin(), b.end());
  return map;
}

}  // namespace flip::agent::testing
