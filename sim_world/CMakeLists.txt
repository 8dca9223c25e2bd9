# flip_world, the world process: a library of pure parts (schedule, ground truth, collisions,
# finish, lockstep, pacing, map) without DDS, and the executable build/sim_world/flip_world.
add_library(flip_sim_world STATIC
  src/agent_tracks.cpp
  src/collision_tracker.cpp
  src/finish.cpp
  src/lockstep.cpp
  src/options.cpp
  src/pacing.cpp
  src/readiness.cpp
  src/schedule.cpp
  src/world_map.cpp
  src/world_sim.cpp)
add_library(flip::sim_world ALIAS flip_sim_world)
target_include_directories(flip_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# messages.hpp and link types only: the library itself never touches a DDS entity.
target_link_libraries(flip_sim_world
  PUBLIC flip::world flip::scenario flip::planning flip::common flip::transport
  PRIVATE flip_warnings)

# The executable is named flip_world; the target is not (core/world's library owns that name).
add_executable(flip_world_process app/main.cpp app/world_node.cpp app/world_node_report.cpp)
set_target_properties(flip_world_process PROPERTIES OUTPUT_NAME flip_world)
target_link_libraries(flip_world_process PRIVATE flip::sim_world flip::scenario_network flip::transport
                      flip_warnings)
