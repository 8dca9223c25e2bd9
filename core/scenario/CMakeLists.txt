# Scenario files: the YAML format of docs/scenario_format.md, its loader, validator and writer.
# Links flip::planning only to ask makeFormation which agent counts a formation shape allows.
find_package(yaml-cpp REQUIRED)

add_library(flip_scenario STATIC
  src/emit.cpp
  src/formation.cpp
  src/loader.cpp
  src/overrides.cpp
  src/parse_events.cpp
  src/parse_sections.cpp
  src/scenario.cpp
  src/validate.cpp
  src/yaml_reader.cpp)
add_library(flip::scenario ALIAS flip_scenario)
target_include_directories(flip_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_scenario
  PUBLIC flip::common Eigen3::Eigen
  PRIVATE flip::planning yaml-cpp flip_warnings)
set_target_properties(flip_scenario PROPERTIES POSITION_INDEPENDENT_CODE ON)
