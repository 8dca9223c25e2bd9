# The in-process check of the whole method (a test tool, not the product) and flip_demo.
add_library(flip_harness STATIC src/harness.cpp)
target_include_directories(flip_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# flip::agent: the same fault motions a flip_agent flies.
target_link_libraries(flip_harness PUBLIC flip::planning flip::world flip::protocol
                      PRIVATE flip::agent flip_warnings)

add_executable(flip_demo src/demo_main.cpp)
target_link_libraries(flip_demo PRIVATE flip_harness flip_warnings)
set_target_properties(flip_demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
