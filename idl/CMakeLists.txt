# FLIP DDS messages: fastddsgen turns idl/flip_msgs/*.idl into C++ in the build tree at build time.
# flip_msgs is linked only by core/transport; generated code gets no project warning flags.
find_package(fastrtps 2.9 REQUIRED)
find_package(fastcdr REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(FLIP_MSGS_NAMES NetworkStats Trajectory Clock AgentState GroundTruth ObstacleMap Event Fault Command)
set(FLIP_MSGS_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/flip_msgs)
set(FLIP_MSGS_GEN_ROOT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(FLIP_MSGS_GEN_DIR ${FLIP_MSGS_GEN_ROOT}/flip_msgs)

set(idl_files)
set(gen_sources)
set(gen_headers)
foreach(name ${FLIP_MSGS_NAMES})
  list(APPEND idl_files ${FLIP_MSGS_IDL_DIR}/${name}.idl)
  list(APPEND gen_sources ${FLIP_MSGS_GEN_DIR}/${name}.cxx ${FLIP_MSGS_GEN_DIR}/${name}PubSubTypes.cxx)
  list(APPEND gen_headers ${FLIP_MSGS_GEN_DIR}/${name}.h ${FLIP_MSGS_GEN_DIR}/${name}PubSubTypes.h)
endforeach()

# One fastddsgen call for all files (the JVM start-up dominates: about 1 s in total).
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FLIP_MSGS_GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${FLIP_MSGS_GEN_DIR} -I ${FLIP_MSGS_IDL_DIR} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: generating flip_msgs"
  VERBATIM)

add_library(flip_msgs STATIC ${gen_sources})
target_include_directories(flip_msgs SYSTEM PUBLIC ${FLIP_MSGS_GEN_ROOT})
target_link_libraries(flip_msgs PUBLIC fastrtps fastcdr)
target_compile_features(flip_msgs PUBLIC cxx_std_20)
set_target_properties(flip_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
