# flip_agent: one process per agent. flip::agent holds the pure parts (mission and faults, the
# replanning and broadcast schedules, fault motions, the obstacle field), tested without DDS; the
# executable adds the node (DDS endpoints and the loop) and main.cpp.
add_library(flip_agent_lib STATIC
  src/broadcast_repeats.cpp
  src/fault_state.cpp
  src/mission.cpp
  src/motion.cpp
  src/obstacle_field.cpp
  src/options.cpp
  src/prestart_broadcast.cpp
  src/progress_monitor.cpp
  src/replan_schedule.cpp
  src/sim_clock_follower.cpp)
add_library(flip::agent ALIAS flip_agent_lib)
target_include_directories(flip_agent_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_agent_lib
  PUBLIC flip::planning flip::protocol flip::world flip::command_line
  PRIVATE flip_warnings)

# The agent's file I/O: the per-host distance field cache.
add_library(flip_agent_io STATIC src/esdf_cache.cpp)
target_link_libraries(flip_agent_io PUBLIC flip::agent PRIVATE flip_warnings)

add_executable(flip_agent main.cpp src/agent_node.cpp)
target_link_libraries(flip_agent PRIVATE
  flip::agent flip_agent_io flip::scenario flip::participant_setup flip::transport flip_warnings)
set_target_properties(flip_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/agent)
