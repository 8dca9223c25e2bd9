# One test file per world module, plus world_measure: a timing and memory tool (not a test) for
# the numbers in docs/world.md.
file(GLOB FLIP_WORLD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${FLIP_WORLD_TESTS})
  get_filename_component(name ${src} NAME_WE)
  flip_add_test(NAME world_${name} SOURCES ${src} LIBS flip::world LABEL unit)
endforeach()

add_executable(world_measure world_measure.cpp)
target_link_libraries(world_measure PRIVATE flip::world flip_warnings)
