# Transport suites: the pure pieces behind the DDS layers (label unit) and loopback DDS tests with
# real participants in one process (label dds; 127.0.0.1 only, leased domains).
find_package(fastrtps 2.9 REQUIRED)

# The discovery gates, the RTPS readers and the census: private headers of flip_transport.
flip_add_test(NAME transport_discovery_gates_test SOURCES discovery_gates_test.cpp
              LIBS flip::transport)
target_include_directories(transport_discovery_gates_test
                           PRIVATE ${PROJECT_SOURCE_DIR}/core/transport/src)

# The static endpoint discovery catalogue (private header; Fast DDS checks the XML).
flip_add_test(NAME transport_static_discovery_test SOURCES static_discovery_test.cpp
              LIBS flip::transport fastrtps)
target_include_directories(transport_static_discovery_test
                           PRIVATE ${PROJECT_SOURCE_DIR}/core/transport/src)

# The FLIP_DDS_* overrides.
flip_add_test(NAME transport_overrides_test SOURCES overrides_test.cpp LIBS flip::transport)

# The ROS 2 package's .msg files against the IDL (text only, no ROS needed).
flip_add_test(NAME transport_ros2_msgs_test SOURCES ros2_msgs_test.cpp)
target_compile_definitions(transport_ros2_msgs_test PRIVATE FLIP_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")

foreach(name participant_test endpoint_test emulated_transport_test lease_test)
  flip_add_test(NAME transport_${name} SOURCES ${name}.cpp LIBS flip::transport flip::launch
                LABEL dds TIMEOUT 60)
endforeach()
