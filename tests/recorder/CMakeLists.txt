# flip_recorder: unit suites of its pure parts (label unit) and the real binary fed over loopback
# DDS by the test (label dds).
if(NOT TARGET flip::recorder)
  return()
endif()
foreach(name sample_metrics_test goal_tracker_test run_statistics_test row_writer_test
    recorder_test options_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    flip_add_test(NAME recorder_${name} SOURCES ${name}.cpp LIBS flip::recorder LABEL unit
                  TIMEOUT 60)
  endif()
endforeach()
if(TARGET recorder_recorder_test OR TARGET recorder_row_writer_test)
  find_package(nlohmann_json 3 REQUIRED)
  foreach(name recorder_test row_writer_test)
    if(TARGET recorder_${name})
      target_link_libraries(recorder_${name} PRIVATE nlohmann_json::nlohmann_json)
    endif()
  endforeach()
endif()

if(TARGET flip_recorder AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/recorder_dds_test.cpp)
  find_package(nlohmann_json 3 REQUIRED)
  flip_add_test(NAME recorder_dds_test SOURCES recorder_dds_test.cpp
                LIBS flip::recorder flip::launch nlohmann_json::nlohmann_json LABEL dds TIMEOUT 90)
  target_compile_definitions(recorder_dds_test PRIVATE
    FLIP_RECORDER_EXE="$<TARGET_FILE:flip_recorder>")
  add_dependencies(recorder_dds_test flip_recorder)
endif()
