// Start and goal positions against the ground, the map's extent and its obstacles.
#include "flip/sim_world/placement_check.hpp"

#include "flip/world/collision.hpp"

#include <cstdio>

namespace flip::sim_world {
namespace {

std::string where(int agent, const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof(text), "agent %d at (%.2f, %.2f, %.2f)", agent, p.x(), p.y(), p.z());
  return text;
}

// What is wrong with one position, or "".
std::string problemAt(const Eigen::Vector3d& p, double radius, const WorldMap& map,
                      const world::CollisionWorld& obstacles, bool file_map) {
  char text[128];
  if (p.z() - radius < 0.0) {
    std::snprintf(text, sizeof(text), "below the ground (z < radius %.2f m)", radius);
    return text;
  }
  if (file_map && map.tree->size() > 0) {
    double x0, y0, z0, x1, y1, z1;
    map.tree->getMetricMin(x0, y0, z0);
    map.tree->getMetricMax(x1, y1, z1);
    if (p.x() < x0 || p.x() > x1 || p.y() < y0 || p.y() > y1) {
      std::snprintf(text, sizeof(text), "outside the map's extent x [%.2f, %.2f], y [%.2f, %.2f]",
                    x0, x1, y0, y1);
      return text;
    }
  }
  if (obstacles.sphereCollides(p, radius)) return "inside an obstacle";
  return "";
}

}  // namespace

std::vector<PlacementProblem> checkPlacement(const scenario::Scenario& s, const WorldMap& map,
                                             int max_reported) {
  std::vector<PlacementProblem> problems;
  const Result<std::vector<Placement>> placed = placements(s);
  if (!placed || !map.tree) return problems;  // the loader and buildWorldMap report those
  const world::CollisionWorld obstacles(map.tree);
  const bool file_map = s.world.map.kind == scenario::MapKind::kOctomap;
  for (size_t k = 0; k < placed->size(); ++k) {
    const Placement& f = (*placed)[k];
    const std::string field = k == 0   ? "agents.start_center"
                              : k == 1 ? "agents.goal_center"
                                       : "commands[" + std::to_string(k - 2) + "]";
    int found = 0;
    for (Eigen::Index i = 0; i < f.formation.cols(); ++i) {
      const Eigen::Vector3d p = f.center + f.formation.col(i);
      const std::string reason = problemAt(p, s.agents.radius_m, map, obstacles, file_map);
      if (reason.empty()) continue;
      if (++found <= max_reported) {
        problems.push_back({field, where(static_cast<int>(i), p) + ": " + reason});
      }
    }
    if (found > max_reported) {
      problems.push_back(
          {field, "and " + std::to_string(found - max_reported) + " more agents placed so"});
    }
  }
  return problems;
}

}  // namespace flip::sim_world
