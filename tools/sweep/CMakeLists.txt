# flip_sweep: `./flip sweep`, experiments as grids of flip_launch flights (docs/experiments.md).
# The library holds everything but main() so that the tests can use its parts.
find_package(nlohmann_json 3 REQUIRED)

add_library(flip_sweep_lib STATIC
  src/options.cpp
  src/results.cpp
  src/sweep_check.cpp
  src/sweep_command.cpp
  src/sweep_dir.cpp
  src/sweep_runner.cpp)
add_library(flip::sweep ALIAS flip_sweep_lib)
target_include_directories(flip_sweep_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_sweep_lib
  PUBLIC flip::common flip::command_line flip::scenario nlohmann_json::nlohmann_json
  PRIVATE flip::launch flip_warnings)

add_executable(flip_sweep main.cpp)
target_link_libraries(flip_sweep PRIVATE flip::sweep flip_warnings)
# build/tools/flip_sweep, beside flip_launch, which it starts.
set_target_properties(flip_sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
