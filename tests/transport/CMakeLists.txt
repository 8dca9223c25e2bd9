# Transport suites: pure link-model, sender and validation tests (label unit) and loopback DDS
# tests with real participants in one process (label dds; 127.0.0.1 only, per-process domain).
foreach(name sender_test link_model_test validation_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    flip_add_test(NAME transport_${name} SOURCES ${name}.cpp LIBS flip::transport)
  endif()
endforeach()

# The discovery gates and RTPS readers: private headers of flip_transport, pure logic.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/discovery_gates_test.cpp)
  flip_add_test(NAME transport_discovery_gates_test SOURCES discovery_gates_test.cpp
                LIBS flip::transport)
  target_include_directories(transport_discovery_gates_test
                             PRIVATE ${PROJECT_SOURCE_DIR}/core/transport/src)
endif()

# The static endpoint discovery catalogue (private header; Fast DDS checks the XML).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/static_discovery_test.cpp)
  find_package(fastrtps 2.9 REQUIRED)
  flip_add_test(NAME transport_static_discovery_test SOURCES static_discovery_test.cpp
                LIBS flip::transport fastrtps)
  target_include_directories(transport_static_discovery_test
                             PRIVATE ${PROJECT_SOURCE_DIR}/core/transport/src)
endif()

# The ROS 2 package's .msg files against the IDL (text only, no ROS needed).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs_test.cpp)
  flip_add_test(NAME transport_ros2_msgs_test SOURCES ros2_msgs_test.cpp)
  target_compile_definitions(transport_ros2_msgs_test PRIVATE FLIP_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")
endif()

foreach(name participant_test endpoint_test emulated_transport_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    flip_add_test(NAME transport_${name} SOURCES ${name}.cpp LIBS flip::transport flip::launch
                  LABEL dds TIMEOUT 60)
  endif()
endforeach()

# The real flip_hostile process against a receiver (needs the tool target).
if(TARGET flip_hostile AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hostile_tool_test.cpp)
  flip_add_test(NAME transport_hostile_tool_test SOURCES hostile_tool_test.cpp
                LIBS flip::transport flip::launch
                LABEL dds TIMEOUT 60)
  target_compile_definitions(transport_hostile_tool_test PRIVATE FLIP_HOSTILE_EXE="$<TARGET_FILE:flip_hostile>")
  add_dependencies(transport_hostile_tool_test flip_hostile)
endif()
