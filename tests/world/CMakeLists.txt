# One test file per world module.
file(GLOB FLIP_WORLD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${FLIP_WORLD_TESTS})
  get_filename_component(name ${src} NAME_WE)
  flip_add_test(NAME world_${name} SOURCES ${src} LIBS flip::world LABEL unit)
endforeach()
