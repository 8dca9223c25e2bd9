# flip_transport: the only code that includes Fast DDS. Typed endpoints over the generated
# flip_msgs types, validated conversions (core/protocol's checks), and the transport layers under
# each participant: the emulated network, the discovery gates and the RTPS census.
find_package(fastrtps 2.9 REQUIRED)

# The built-in XML profile is compiled in, so binaries work from any directory or host.
set(FLIP_DDS_PROFILE ${PROJECT_SOURCE_DIR}/idl/flip_dds_profile.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FLIP_DDS_PROFILE})
file(READ ${FLIP_DDS_PROFILE} FLIP_DDS_PROFILE_XML)
configure_file(src/builtin_profile.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_profile.cpp @ONLY)

add_library(flip_transport STATIC
  src/announcement_gate.cpp
  src/catalogue_file.cpp
  src/census_transport.cpp
  src/codec.cpp
  src/discovery_gates.cpp
  src/emulated_transport.cpp
  src/endpoint.cpp
  src/gated_transport.cpp
  src/heartbeat_gate.cpp
  src/log_limiter.cpp
  src/overrides.cpp
  src/participant.cpp
  src/participant_core.cpp
  src/rtps_census.cpp
  src/static_discovery.cpp
  src/topics.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_profile.cpp)
add_library(flip::transport ALIAS flip_transport)
target_include_directories(flip_transport
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flip_transport
  PUBLIC flip::protocol flip::planning flip::common
  PRIVATE flip_msgs fastrtps flip_warnings)
set_target_properties(flip_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The path users can point FASTRTPS_DEFAULT_PROFILES_FILE at when they copy and edit it.
target_compile_definitions(flip_transport PRIVATE FLIP_DDS_PROFILE_PATH="${FLIP_DDS_PROFILE}")
