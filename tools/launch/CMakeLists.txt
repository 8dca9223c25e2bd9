# flip_launch: the process supervisor behind `./flip run` and `./flip check` (docs/processes.md).
# The library holds everything but main() so that the tests can use its parts.
find_package(nlohmann_json 3 REQUIRED)

add_library(flip_launch_lib STATIC
  src/domain_lease.cpp
  src/hosts_file.cpp
  src/hosts_run.cpp
  src/launcher.cpp
  src/options.cpp
  src/process_group.cpp
  src/process_schedule.cpp
  src/run_files.cpp
  src/shm_cleaner.cpp
  src/supervisor.cpp)
add_library(flip::launch ALIAS flip_launch_lib)
target_include_directories(flip_launch_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_launch_lib
  PUBLIC flip::common flip::command_line flip::scenario nlohmann_json::nlohmann_json
  PRIVATE flip::sim_world flip::participant_setup flip::security yaml-cpp flip_warnings)

add_executable(flip_launch main.cpp)
target_link_libraries(flip_launch PRIVATE flip::launch flip_warnings)
# build/tools/flip_launch, beside flip_recorder; the children are found relative to it.
set_target_properties(flip_launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
