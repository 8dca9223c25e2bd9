// Forest, file or empty map for the world process, and its ObstacleMap message.
#include "flip/sim_world/world_map.hpp"

#include "flip/scenario/formation.hpp"

#include "flip/sim_world/schedule.hpp"
#include "flip/world/map_io.hpp"

#include <algorithm>
#include <utility>

namespace flip::sim_world {
namespace {

world::Aabb boxOf(const Eigen::Vector3d& center, const Eigen::Matrix3Xd& formation, double margin) {
  world::Aabb box{center, center};
  for (Eigen::Index i = 0; i < formation.cols(); ++i) {
    box.min = box.min.cwiseMin(center + formation.col(i));
    box.max = box.max.cwiseMax(center + formation.col(i));
  }
  return box.inflated(margin);
}

world::Aabb flightBox(const std::vector<Eigen::Vector3d>& points, double margin, double headroom) {
  world::Aabb box{points.front(), points.front()};
  for (const Eigen::Vector3d& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  box.min.head<2>().array() -= margin;
  box.max.head<2>().array() += margin;
  box.max.z() += headroom;
  return box;
}

}  // namespace

Result<std::vector<Placement>> placements(const scenario::Scenario& s) {
  Result<Eigen::Matrix3Xd> initial = scenario::desiredFormation(s.agents.formation, s.agents.count);
  if (!initial) {
    return Error{"agents.formation: " + initial.error().message};
  }
  std::vector<Placement> out{{s.agents.start_center, *initial}, {s.agents.goal_center, *initial}};
  Placement goal = out.back();
  for (size_t i = 0; i < s.commands.size(); ++i) {
    const scenario::CommandSpec& c = s.commands[i];
    if (c.formation) {
      Result<Eigen::Matrix3Xd> shape = scenario::desiredFormation(*c.formation, s.agents.count);
      if (!shape) {
        return Error{"commands[" + std::to_string(i) + "].formation: " + shape.error().message};
      }
      goal.formation = *shape;
    }
    if (c.goal_center) {
      goal.center = *c.goal_center;
    }
    out.push_back(goal);
  }
  return out;
}

Result<std::vector<Eigen::Vector3d>> flightPoints(const scenario::Scenario& scenario) {
  Result<std::vector<Placement>> placed = placements(scenario);
  if (!placed) {
    return placed.error();
  }
  std::vector<Eigen::Vector3d> points;
  for (const Placement& p : *placed) {
    for (Eigen::Index i = 0; i < p.formation.cols(); ++i) {
      points.emplace_back(p.center + p.formation.col(i));
    }
  }
  return points;
}

Result<std::vector<world::Aabb>> keepOutBoxes(const scenario::Scenario& scenario,
                                              const MapParams& params) {
  Result<std::vector<Placement>> placed = placements(scenario);
  if (!placed) {
    return placed.error();
  }
  const double margin = scenario.agents.radius_m + params.keep_out_margin_m;
  std::vector<world::Aabb> boxes;
  for (const Placement& p : *placed) {
    boxes.push_back(boxOf(p.center, p.formation, margin));
  }
  return boxes;
}

world::ForestParams forestParams(const scenario::Scenario& scenario,
                                 std::vector<world::Aabb> keep_out) {
  const scenario::ForestSpec& f = scenario.world.map.forest;
  world::ForestParams p;
  p.region = world::Aabb{f.region_min, f.region_max};
  p.cylinder_count = f.obstacle_count;
  p.cylinder_density_per_m2 = 0.0;
  p.radius_min_m = f.radius_min_m;
  p.radius_max_m = f.radius_max_m;
  p.height_min_m = f.height_min_m;
  p.height_max_m = f.height_max_m;
  p.floor_to_ceiling = f.height_min_m >= f.region_max.z() - f.region_min.z();
  p.min_center_distance_m = 2.0 * (f.radius_max_m + scenario.agents.radius_m);
  p.ring_count = f.ring_count;
  p.ring_center_z_min_m = std::max(p.ring_center_z_min_m, f.region_min.z());
  p.ring_center_z_max_m = std::min(p.ring_center_z_max_m, f.region_max.z());
  p.keep_out = std::move(keep_out);
  p.resolution_m = f.resolution_m;
  p.seed = f.seed;
  return p;
}

Result<WorldMap> buildWorldMap(const scenario::Scenario& scenario, const MapParams& params) {
  Result<std::vector<Eigen::Vector3d>> points = flightPoints(scenario);
  if (!points) {
    return points.error();
  }
  world::Aabb bounds = flightBox(*points, params.bounds_margin_m, params.headroom_m);
  WorldMap map;
  protocol::ObstacleMap& msg = map.message;
  const scenario::MapSpec& spec = scenario.world.map;
  if (spec.kind == scenario::MapKind::kForest) {
    Result<std::vector<world::Aabb>> boxes = keepOutBoxes(scenario, params);
    if (!boxes) {
      return boxes.error();
    }
    world::Forest forest = world::generateForest(forestParams(scenario, std::move(*boxes)));
    if (forest.status == world::ForestStatus::kInvalidParams || !forest.tree) {
      return Error{"world.map.forest: the forest generator rejected the parameters"};
    }
    map.tree = forest.tree;
    map.obstacles = forest.obstacles;
    map.incomplete = forest.status == world::ForestStatus::kIncomplete;
    msg.seed = spec.forest.seed;
    msg.source = "generated:forest";
    bounds.min = bounds.min.cwiseMin(spec.forest.region_min);
    bounds.max = bounds.max.cwiseMax(spec.forest.region_max);
    map.summary = "forest seed " + std::to_string(spec.forest.seed) + ": " +
                  std::to_string(forest.obstacles.cylinders.size()) + "/" +
                  std::to_string(forest.requested_cylinders) + " cylinders, " +
                  std::to_string(forest.obstacles.rings.size()) + "/" +
                  std::to_string(forest.requested_rings) + " rings";
  } else if (spec.kind == scenario::MapKind::kOctomap) {
    Result<std::shared_ptr<octomap::OcTree>> tree = world::loadOctree(spec.octomap_file);
    if (!tree) {
      return Error{"world.map.octomap_file: " + tree.error().message};
    }
    map.tree = *tree;
    msg.source = spec.octomap_file;
    double x0, y0, z0, x1, y1, z1;
    map.tree->getMetricMin(x0, y0, z0);
    map.tree->getMetricMax(x1, y1, z1);
    if (map.tree->size() > 0) {
      bounds.min = bounds.min.cwiseMin(Eigen::Vector3d(x0, y0, z0));
      bounds.max = bounds.max.cwiseMax(Eigen::Vector3d(x1, y1, z1));
    }
    map.summary = "octomap " + spec.octomap_file + ": " +
                  std::to_string(map.tree->getNumLeafNodes()) + " leaves";
  } else {
    map.tree = std::make_shared<octomap::OcTree>(spec.forest.resolution_m);
    msg.source = "generated:empty";
    map.summary = "empty";
  }
  bounds.min.z() = std::min(bounds.min.z(), 0.0);
  msg.version = 1;
  msg.resolution = map.tree->getResolution();
  msg.bounds_min = bounds.min;
  msg.bounds_max = bounds.max;
  if (params.serialize) {
    const std::string bytes = world::serializeOctree(*map.tree);
    msg.octomap_binary.assign(bytes.begin(), bytes.end());
    map.summary += ", " + std::to_string(bytes.size()) + " bytes";
  }
  return map;
}

}  // namespace flip::sim_world
