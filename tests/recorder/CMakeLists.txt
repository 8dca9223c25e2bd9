# flip_recorder: unit suites of its pure parts (label unit) and the real binary fed over loopback
# DDS by the test (label dds).
find_package(nlohmann_json 3 REQUIRED)
foreach(name sample_metrics_test goal_tracker_test run_statistics_test row_writer_test
    recorder_test options_test)
  flip_add_test(NAME recorder_${name} SOURCES ${name}.cpp
                LIBS flip::recorder nlohmann_json::nlohmann_json LABEL unit TIMEOUT 60)
endforeach()

flip_add_test(NAME recorder_dds_test SOURCES recorder_dds_test.cpp
              LIBS flip::recorder flip::transport flip::launch nlohmann_json::nlohmann_json
              LABEL dds TIMEOUT 90)
target_compile_definitions(recorder_dds_test PRIVATE
  FLIP_RECORDER_EXE="$<TARGET_FILE:flip_recorder>")
add_dependencies(recorder_dds_test flip_recorder)
