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
