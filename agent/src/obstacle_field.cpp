// The agent's ESDF from a map sample.
#include "flip/agent/obstacle_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "flip/world/map_io.hpp"

namespace flip::agent {

world::EsdfParams esdfParamsFor(const protocol::ObstacleMap& map, double resolution_m) {
  auto down = [&](double v) { return std::floor(v / resolution_m) * resolution_m; };
  auto up = [&](double v) { return std::ceil(v / resolution_m) * resolution_m; };
  world::EsdfParams p;
  p.bounds = world::Aabb{
      Eigen::Vector3d(down(map.bounds_min.x() - kEsdfMarginM),
                      down(map.bounds_min.y() - kEsdfMarginM), 0.0),
      Eigen::Vector3d(up(map.bounds_max.x() + kEsdfMarginM), up(map.bounds_max.y() + kEsdfMarginM),
                      up(std::max(map.bounds_max.z(), 1.0)))};
  p.resolution_m = resolution_m;
  p.floor_enabled = true;
  p.floor_z_m = 0.0;
  p.ceiling_enabled = true;
  p.ceiling_z_m = p.bounds.max.z();
  return p;
}

Result<std::unique_ptr<world::EsdfMap>> buildObstacleField(const protocol::ObstacleMap& map) {
  auto tree = world::deserializeOctree(
      std::string_view(reinterpret_cast<const char*>(map.octomap_binary.data()),
                       map.octomap_binary.size()),
      "rt/flip/map");
  if (!tree) {
    return tree.error();
  }
  world::EsdfBuild built = world::EsdfMap::build(**tree, esdfParamsFor(map));
  if (built.map == nullptr) {
    return Error{std::string("ESDF not built: ") + world::toString(built.status)};
  }
  return std::move(built.map);
}

}  // namespace flip::agent
