# The scenario's network section as the transport's NetworkEmulation: one conversion shared by the
# world, the agents and the recorder, so every process impairs the same links the same way.
add_library(flip_scenario_network STATIC src/network_emulation.cpp)
add_library(flip::scenario_network ALIAS flip_scenario_network)
target_include_directories(flip_scenario_network PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_scenario_network
  PUBLIC flip::scenario flip::transport flip::common
  PRIVATE flip_warnings)
set_target_properties(flip_scenario_network PROPERTIES POSITION_INDEPENDENT_CODE ON)
