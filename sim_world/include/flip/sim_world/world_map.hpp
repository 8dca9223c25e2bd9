// The run's obstacle map from the scenario: a seeded forest (start and goal areas kept free), an
// OctoMap .bt file, or nothing; and the ObstacleMap message the world publishes once.
#pragma once

#include "flip/common/result.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/world/aabb.hpp"
#include "flip/world/forest.hpp"

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace flip::sim_world {

struct MapParams {
  // m added around the agents' start and goal positions (beyond agents.radius_m) to form the
  // keep-out boxes no obstacle may touch. Raise it if agents must climb out of a tight start.
  double keep_out_margin_m = 1.0;
  // m added horizontally around the flight area (starts, goals, map) for the message's bounds,
  // the volume the agents' distance fields cover.
  double bounds_margin_m = 2.0;
  // m of headroom above the highest start or goal position in the bounds (maps lower than that).
  double headroom_m = 1.0;
  // false: leave message.octomap_binary empty (a check that only needs the tree; OctoMap's
  // writer also prints to stderr).
  bool serialize = true;
};

struct WorldMap {
  std::shared_ptr<octomap::OcTree> tree;  // never null; no occupied leaf for an empty map
  protocol::ObstacleMap message;          // ready to publish (version 1)
  world::ObstacleSet obstacles;           // a forest's cylinders and rings (empty otherwise)
  std::string summary;                    // one line for the log, e.g. "forest seed 20: 30/30 ..."
  bool incomplete = false;                // a forest with fewer obstacles than asked for
};

// Every formation the agents take, with its centre: [0] the start, [1] the goal, then one per
// scenario command in order (commands[i] at [i + 2]), each keeping what the command leaves out.
// Errors are desiredFormation's, naming the field.
struct Placement {
  Eigen::Vector3d center;
  Eigen::Matrix3Xd formation;
};
Result<std::vector<Placement>> placements(const scenario::Scenario& scenario);

// Where the formation flies: every start and every goal (also after the scenario's goal and
// formation commands), as agent-centre points. Errors are desiredFormation's.
Result<std::vector<Eigen::Vector3d>> flightPoints(const scenario::Scenario& scenario);

// The boxes a forest keeps free: the start formation's and each goal formation's bounding box,
// grown by agents.radius_m + keep_out_margin_m.
Result<std::vector<world::Aabb>> keepOutBoxes(const scenario::Scenario& scenario,
                                              const MapParams& params);

// world.map.forest as world::ForestParams: the region, counts, ranges, seed and resolution as
// given; cylinders span floor to ceiling when height_m's minimum reaches the region's height;
// centres at least 2 (radius max + agents.radius_m) apart, so a drone fits between trunks.
world::ForestParams forestParams(const scenario::Scenario& scenario,
                                 std::vector<world::Aabb> keep_out);

// Generates or loads the map (world.map.kind) and serializes it. Errors: a .bt file that does not
// load, forest parameters the generator rejects, or a formation that cannot be made.
Result<WorldMap> buildWorldMap(const scenario::Scenario& scenario, const MapParams& params = {});

}  // namespace flip::sim_world
