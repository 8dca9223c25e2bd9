# One test file per planning module.
file(GLOB FLIP_PLANNING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${FLIP_PLANNING_TESTS})
  get_filename_component(name ${src} NAME_WE)
  flip_add_test(NAME planning_${name} SOURCES ${src} LIBS flip::planning)
endforeach()
