# flip_agent: one process per agent. The library holds the node (DDS endpoints + planner loop) and
# the pure motion helpers; main.cpp only parses, constructs and runs.
add_library(flip_agent_lib STATIC src/agent_node.cpp src/motion.cpp)
target_include_directories(flip_agent_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_agent_lib
  PUBLIC flip::planning flip::world flip::scenario flip::transport
  PRIVATE flip::scenario_network flip_warnings)

add_executable(flip_agent src/main.cpp)
target_link_libraries(flip_agent PRIVATE flip_agent_lib flip_warnings)
set_target_properties(flip_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/agent)
