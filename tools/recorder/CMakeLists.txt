# flip_recorder: the run's record (docs/runtime.md, Recorder). flip_recorder_lib holds the parts
# without DDS (metrics per sample, statistics, goal tracking, file writers) so the tests can use
# them; the executable adds the participant and the wait loop.
find_package(nlohmann_json 3 REQUIRED)

add_library(flip_recorder_lib STATIC
  src/goal_tracker.cpp
  src/options.cpp
  src/record_lines.cpp
  src/recorder.cpp
  src/recorder_output.cpp
  src/row_writer.cpp
  src/run_statistics.cpp
  src/sample_metrics.cpp
  src/summary.cpp)
add_library(flip::recorder ALIAS flip_recorder_lib)
target_include_directories(flip_recorder_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# flip::transport for the plain message structs of messages.hpp (and link_model.hpp); no DDS
# header is included by this library.
target_link_libraries(flip_recorder_lib
  PUBLIC flip::common flip::planning flip::world flip::scenario flip::transport Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json flip_warnings)

add_executable(flip_recorder src/main.cpp src/recorder_node.cpp)
# flip::scenario_network: the scenario's network section as the participant's emulation.
target_link_libraries(flip_recorder PRIVATE flip::recorder flip::scenario_network flip_warnings)
set_target_properties(flip_recorder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)

# recorder_measure: CPU cost of one ground-truth sample (docs: tools/recorder numbers in the
# report); not a test.
add_executable(recorder_measure src/measure_main.cpp)
target_link_libraries(recorder_measure PRIVATE flip::recorder flip_warnings)
set_target_properties(recorder_measure PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
