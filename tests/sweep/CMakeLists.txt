# flip_sweep's parts (unit) and flip_sweep end to end with a stand-in flip_launch (integration).
find_package(nlohmann_json 3 REQUIRED)
foreach(name results_test sweep_dir_test sweep_check_test)
  string(REGEX REPLACE "^sweep_" "" short ${name})
  flip_add_test(NAME sweep_${short} SOURCES ${name}.cpp LIBS flip::sweep LABEL unit TIMEOUT 60)
  target_compile_definitions(sweep_${short} PRIVATE
    FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endforeach()

add_executable(flip_fake_launch fake_launch.cpp)
target_link_libraries(flip_fake_launch PRIVATE flip_warnings)

flip_add_test(NAME sweep_runner_test SOURCES sweep_runner_test.cpp LIBS flip::sweep
  LABEL integration TIMEOUT 120)
add_dependencies(sweep_runner_test flip_sweep flip_fake_launch)
target_compile_definitions(sweep_runner_test PRIVATE
  FLIP_SWEEP_BIN="$<TARGET_FILE:flip_sweep>"
  FLIP_FAKE_LAUNCH_BIN="$<TARGET_FILE:flip_fake_launch>")
