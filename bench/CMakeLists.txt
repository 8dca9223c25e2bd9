# Benchmarks behind `./flip bench` (docs/benchmarks.md). flip_bench: one JSON line per run
# (`flip_bench ofps ...`, `flip_bench plan ...`). world_measure and recorder_measure: the timing
# and memory numbers of docs/world.md and tools/recorder/README.md (`./flip bench world|recorder`).
add_executable(flip_bench main.cpp ofps_bench.cpp plan_bench.cpp)
target_link_libraries(flip_bench PRIVATE flip::planning flip::world flip_warnings)

add_executable(world_measure world_measure.cpp)
target_link_libraries(world_measure PRIVATE flip::world flip_warnings)

add_executable(recorder_measure recorder_measure.cpp)
target_link_libraries(recorder_measure PRIVATE flip::recorder flip_warnings)

# report_measure: flip_report's time and page size on a large synthetic run, and with --browser 1
# the page's load time and replay frame rate in headless Chromium (`./flip bench report`).
add_executable(report_measure report_measure.cpp)
target_link_libraries(report_measure PRIVATE flip::report flip::scenario flip::sim_world
  flip_warnings)
add_dependencies(report_measure flip_report_assets)
target_compile_definitions(report_measure PRIVATE
  FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
