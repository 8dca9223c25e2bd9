# GoogleTest suites under CTest. Labels: unit (fast, in-process), dds (loopback DDS in one or two
# processes), integration (multi-process runs). Every test has a timeout.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(flip_test_support INTERFACE)
target_include_directories(flip_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(flip_test_support INTERFACE GTest::gtest GTest::gtest_main Eigen3::Eigen)

# flip_add_test(NAME name SOURCES a.cpp ... LIBS lib ... [LABEL unit] [TIMEOUT seconds])
function(flip_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} flip_test_support flip_warnings)
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# One folder per source folder (tests/launch tests tools/launch, tests/sim_world tests sim_world,
# ...), plus the multi-process flights and the architecture rules. None is optional: a renamed
# folder must break the configure step.
add_subdirectory(support)
add_subdirectory(architecture)
add_subdirectory(planning)
add_subdirectory(protocol)
add_subdirectory(world)
add_subdirectory(scenario)
add_subdirectory(security)
add_subdirectory(transport)
add_subdirectory(participant_setup)
add_subdirectory(agent)
add_subdirectory(sim_world)
add_subdirectory(launch)
add_subdirectory(sweep)
add_subdirectory(report)
add_subdirectory(recorder)
add_subdirectory(hostile)
add_subdirectory(harness)
add_subdirectory(integration)
