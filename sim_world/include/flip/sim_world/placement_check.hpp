// Where the scenario puts the agents, against its map: every start and goal position (the initial
// formation's, and those of the goal and formation commands) must clear the ground, lie over the
// map's known area and touch no obstacle. `flip check` and `flip run` report each agent that
// does not: an agent placed in a wall cannot plan its way out.
#pragma once

#include "flip/scenario/scenario.hpp"
#include "flip/sim_world/world_map.hpp"

#include <string>
#include <vector>

namespace flip::sim_world {

struct PlacementProblem {
  std::string field;   // "agents.start_center", "agents.goal_center" or "commands[i]"
  std::string reason;  // "agent 3 at (1.8, 0, -1.4): below the ground (z < radius 0.15 m)"
};

// At most `max_reported` problems per field; a last one says how many more there were.
std::vector<PlacementProblem> checkPlacement(const scenario::Scenario& scenario,
                                             const WorldMap& map, int max_reported = 10);

}  // namespace flip::sim_world
