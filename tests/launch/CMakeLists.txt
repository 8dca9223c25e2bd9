# The launcher's parts (unit) and flip_launch end to end with stand-in children (integration).
find_package(nlohmann_json 3 REQUIRED)
foreach(name options_test domain_lease_test shm_cleaner_test run_files_test process_group_test
    hosts_file_test
    process_schedule_test)
  flip_add_test(NAME launch_${name} SOURCES ${name}.cpp LIBS flip::launch LABEL unit TIMEOUT 60)
endforeach()

# Stand-in for flip_world, flip_recorder and flip_agent (see fake_process.cpp).
add_executable(flip_fake_process fake_process.cpp)
target_link_libraries(flip_fake_process PRIVATE flip::scenario flip_warnings)

flip_add_test(NAME launch_supervisor_test SOURCES supervisor_test.cpp
  LIBS nlohmann_json::nlohmann_json LABEL integration TIMEOUT 90)
add_dependencies(launch_supervisor_test flip_launch flip_fake_process)
target_compile_definitions(launch_supervisor_test PRIVATE
  FLIP_LAUNCH_BIN="$<TARGET_FILE:flip_launch>"
  FLIP_FAKE_BIN="$<TARGET_FILE:flip_fake_process>")
