# World model: OctoMap maps (seeded forest, .bt files), the planner's signed ESDF, FCL collision
# checks. Depends on the planning library (for the DistanceField interface), OctoMap and FCL.
find_package(octomap REQUIRED)
find_package(fcl 0.7 REQUIRED)

file(GLOB FLIP_WORLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(flip_world STATIC ${FLIP_WORLD_SOURCES})
add_library(flip::world ALIAS flip_world)
target_include_directories(flip_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OctoMap types appear in the public headers; FCL stays behind collision.cpp.
target_include_directories(flip_world SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(flip_world
  PUBLIC flip::planning flip::common ${OCTOMAP_LIBRARIES}
  PRIVATE fcl flip_warnings)
set_target_properties(flip_world PROPERTIES POSITION_INDEPENDENT_CODE ON)
