cmake_minimum_required(VERSION 3.22)
project(flip VERSION 0.1.0 LANGUAGES CXX)

# FLIP swarm runtime: core planning library (Eigen only), world model (OctoMap, FCL), Fast DDS
# transport, and the agent / world / recorder / launcher processes. Targets only, no global flags.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLIP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FLIP_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Warnings for our own code only (generated DDS code does not link this).
add_library(flip_warnings INTERFACE)
target_compile_options(flip_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

if(FLIP_BUILD_TESTS)
  enable_testing()
endif()

# Every part, in the order of the dependency arrows (no target links upwards). A folder that is
# renamed or removed must break the configure step, so none of them is optional.
add_subdirectory(core/common)
add_subdirectory(core/planning)
add_subdirectory(core/protocol)
add_subdirectory(core/world)
add_subdirectory(core/scenario)
add_subdirectory(idl)
add_subdirectory(core/security)
add_subdirectory(core/transport)
add_subdirectory(core/participant_setup)
add_subdirectory(agent)
add_subdirectory(sim_world)
add_subdirectory(tools)
if(FLIP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLIP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
