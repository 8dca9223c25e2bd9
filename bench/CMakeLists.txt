# flip_bench: one JSON line per run (`flip_bench ofps ...`, `flip_bench plan ...`); see docs/benchmarks.md.
# plan_bench.cpp is optional: without it, main.cpp's weak runPlanBench reports "not built".
set(FLIP_BENCH_SOURCES main.cpp ofps_bench.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plan_bench.cpp)
  list(APPEND FLIP_BENCH_SOURCES plan_bench.cpp)
endif()
add_executable(flip_bench ${FLIP_BENCH_SOURCES})
target_link_libraries(flip_bench PRIVATE flip::planning flip_warnings)
if(TARGET flip::world)
  target_link_libraries(flip_bench PRIVATE flip::world)
endif()
