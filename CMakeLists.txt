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

# Each part is added when present; the order follows the dependency arrows (no target links upwards).
foreach(part
    core/common core/planning core/world core/scenario
    idl core/transport core/scenario_network
    agent sim_world tools bench tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    if(part STREQUAL "tests" AND NOT FLIP_BUILD_TESTS)
      continue()
    endif()
    if(part STREQUAL "bench" AND NOT FLIP_BUILD_BENCH)
      continue()
    endif()
    add_subdirectory(${part})
  endif()
endforeach()
