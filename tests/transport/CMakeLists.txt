# Transport suites: pure link-model, sender and validation tests (label unit) and loopback DDS
# tests with real participants in one process (label dds; 127.0.0.1 only, per-process domain).
foreach(name sender_test link_model_test validation_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    flip_add_test(NAME transport_${name} SOURCES ${name}.cpp LIBS flip::transport)
  endif()
endforeach()

foreach(name participant_test endpoint_test emulated_transport_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    flip_add_test(NAME transport_${name} SOURCES ${name}.cpp LIBS flip::transport LABEL dds TIMEOUT 60)
  endif()
endforeach()
