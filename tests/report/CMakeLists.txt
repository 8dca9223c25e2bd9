# flip_report's parts (unit) and its pages in headless Chromium (integration: report_browser_test).
find_package(nlohmann_json 3 REQUIRED)
foreach(name base64 csv_table page_writer replay report_command run_events run_page scene series
    sweep_page)
  flip_add_test(NAME report_${name}_test SOURCES ${name}_test.cpp
    LIBS flip::report flip::scenario flip::protocol LABEL unit TIMEOUT 60)
  target_compile_definitions(report_${name}_test PRIVATE
    FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endforeach()
add_dependencies(report_report_command_test flip_report_assets)

# Headless Chromium over a real smoke20 flight and a flip_sweep sweep (stand-in flights). The
# fixture makes the reports once (serial: it flies); the browser tests require it.
set(FLIP_REPORT_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/browser_fixture)
add_executable(report_browser_fixture report_browser_fixture.cpp)
target_link_libraries(report_browser_fixture PRIVATE flip_test_support flip_warnings)
add_dependencies(report_browser_fixture flip_report flip_report_assets flip_launch
  flip_world_process flip_recorder flip_agent flip_sweep flip_fake_launch)
target_compile_definitions(report_browser_fixture PRIVATE
  FLIP_LAUNCH_BIN="$<TARGET_FILE:flip_launch>"
  FLIP_REPORT_BIN="$<TARGET_FILE:flip_report>"
  FLIP_SWEEP_BIN="$<TARGET_FILE:flip_sweep>"
  FLIP_FAKE_LAUNCH_BIN="$<TARGET_FILE:flip_fake_launch>"
  FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_test(NAME ReportBrowserFixture.FlySmoke20AndReportItAndASweep
  COMMAND report_browser_fixture ${FLIP_REPORT_FIXTURE_DIR})
set_tests_properties(ReportBrowserFixture.FlySmoke20AndReportItAndASweep PROPERTIES
  FIXTURES_SETUP report_pages LABELS integration TIMEOUT 600 RUN_SERIAL TRUE)

add_executable(report_browser_test report_browser_test.cpp)
target_link_libraries(report_browser_test PRIVATE flip::report flip_test_support flip_warnings)
add_dependencies(report_browser_test report_browser_fixture)
target_compile_definitions(report_browser_test PRIVATE
  FLIP_REPORT_FIXTURE_DIR="${FLIP_REPORT_FIXTURE_DIR}")
gtest_discover_tests(report_browser_test
  PROPERTIES LABELS integration TIMEOUT 180 FIXTURES_REQUIRED report_pages
  DISCOVERY_TIMEOUT 60)

# The page's parts (tools/report/web/src/) joined by the build parse as one plain script.
find_program(FLIP_NODE node REQUIRED)
add_test(NAME ReportPageScript.TheJoinedPartsParseAsOneScript
  COMMAND ${FLIP_NODE} --check ${CMAKE_BINARY_DIR}/tools/report_assets/report.js)
set_tests_properties(ReportPageScript.TheJoinedPartsParseAsOneScript PROPERTIES
  LABELS unit TIMEOUT 60)
