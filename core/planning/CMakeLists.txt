# Pure planning maths: Eigen only. No DDS, no I/O, no clock.
# Sources are globbed per directory so that a new module is one .cpp and one header.
file(GLOB FLIP_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(flip_planning STATIC ${FLIP_PLANNING_SOURCES})
add_library(flip::planning ALIAS flip_planning)
target_include_directories(flip_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_planning PUBLIC Eigen3::Eigen flip::common PRIVATE flip_warnings)
set_target_properties(flip_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)
