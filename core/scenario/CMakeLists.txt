# Scenario files: the YAML format of docs/scenario_format.md, its loader, validator and writer.
# Links flip::planning for the formations and the planner parameters a scenario sets, and
# flip::protocol for the fault model it shares with the wire (protocol::Fault).
find_package(yaml-cpp REQUIRED)

add_library(flip_scenario STATIC
  src/emit.cpp
  src/formation.cpp
  src/loader.cpp
  src/overrides.cpp
  src/parse_events.cpp
  src/parse_sections.cpp
  src/planner_params.cpp
  src/scenario.cpp
  src/sweep.cpp
  src/validate.cpp
  src/yaml_reader.cpp)
add_library(flip::scenario ALIAS flip_scenario)
target_include_directories(flip_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_scenario
  PUBLIC flip::protocol flip::planning flip::common Eigen3::Eigen
  PRIVATE yaml-cpp flip_warnings)
set_target_properties(flip_scenario PROPERTIES POSITION_INDEPENDENT_CODE ON)
