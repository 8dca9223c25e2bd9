# The runtime's protocol without DDS: the plain message structs, the run's participant layout,
# sender ids, sample validation, the emulated link model and the agent status codes. The world,
# the recorder and the agents' pure parts use it without linking Fast DDS; core/transport maps it
# to the wire. tests/architecture checks that no source here includes a Fast DDS header.
add_library(flip_protocol STATIC
  src/host_layout.cpp
  src/link_model.cpp
  src/messages.cpp
  src/sender_id.cpp
  src/validation.cpp)
add_library(flip::protocol ALIAS flip_protocol)
target_include_directories(flip_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_protocol PUBLIC flip::planning flip::common Eigen3::Eigen PRIVATE flip_warnings)
set_target_properties(flip_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
