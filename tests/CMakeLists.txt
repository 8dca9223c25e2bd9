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

foreach(suite common planning world scenario transport runtime recorder harness world_process agent integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
