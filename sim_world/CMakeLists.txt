# flip_world, the world process. flip::sim_world holds the pure parts (schedule, ground truth,
# collisions, finish, lockstep, pacing, map, options) without DDS; the executable
# build/sim_world/flip_world adds the node (DDS endpoints and the loop) and main.cpp.
find_package(nlohmann_json 3 REQUIRED)
add_library(flip_sim_world STATIC
  src/agent_tracks.cpp
  src/collision_tracker.cpp
  src/finish.cpp
  src/lockstep.cpp
  src/options.cpp
  src/pacing.cpp
  src/clock_governor.cpp
  src/placement_check.cpp
  src/readiness.cpp
  src/schedule.cpp
  src/world_checkpoint.cpp
  src/world_map.cpp
  src/world_sim.cpp)
add_library(flip::sim_world ALIAS flip_sim_world)
target_include_directories(flip_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_sim_world
  PUBLIC flip::world flip::scenario flip::planning flip::protocol flip::common flip::command_line
  PRIVATE nlohmann_json::nlohmann_json flip_warnings)

# The executable is named flip_world; the target is not (core/world's library owns that name).
add_executable(flip_world_process main.cpp src/world_node.cpp src/world_node_report.cpp
  src/world_node_resume.cpp)
set_target_properties(flip_world_process PROPERTIES OUTPUT_NAME flip_world)
target_link_libraries(flip_world_process PRIVATE
  flip::sim_world flip::participant_setup flip::transport flip_warnings)
