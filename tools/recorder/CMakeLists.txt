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
  src/recorder_resume.cpp
  src/row_writer.cpp
  src/run_statistics.cpp
  src/sample_metrics.cpp
  src/summary.cpp)
add_library(flip::recorder ALIAS flip_recorder_lib)
target_include_directories(flip_recorder_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# No DDS here: flip::protocol has the messages the recorder reads.
target_link_libraries(flip_recorder_lib
  PUBLIC flip::common flip::command_line flip::planning flip::world flip::scenario flip::protocol Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json flip_warnings)

# The node (participant and wait loop) and main.cpp.
add_executable(flip_recorder main.cpp src/recorder_node.cpp)
target_link_libraries(flip_recorder PRIVATE
  flip::recorder flip::participant_setup flip::transport flip_warnings)
set_target_properties(flip_recorder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
