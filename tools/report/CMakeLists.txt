# flip_report: `./flip report`, the HTML report of runs and sweeps (docs/report.md). The library
# holds everything but main() so that the tests can use its parts (the browser driver included).
find_package(nlohmann_json 3 REQUIRED)
find_package(octomap REQUIRED)

add_library(flip_report_lib STATIC
  src/base64.cpp
  src/browser.cpp
  src/csv_table.cpp
  src/figures.cpp
  src/json_numbers.cpp
  src/options.cpp
  src/page_writer.cpp
  src/replay.cpp
  src/report_command.cpp
  src/run_events.cpp
  src/run_page.cpp
  src/scene.cpp
  src/series.cpp
  src/sweep_page.cpp
  src/text_file.cpp)
add_library(flip::report ALIAS flip_report_lib)
target_include_directories(flip_report_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_report_lib
  PUBLIC flip::common flip::command_line flip::world nlohmann_json::nlohmann_json
  PRIVATE flip::sim_world flip::scenario flip::planning flip::protocol flip::sweep flip::recorder
    flip_warnings)

# The page's assets, staged beside the executable: our script (web/src/*.js joined into report.js)
# and style, three.js r111 from
# Debian's libjs-three, uPlot from npm (pinned in web/package-lock.json; tools/setup.sh runs
# `npm ci`). A missing file is left out here and named by flip_report when it is needed.
set(FLIP_REPORT_ASSET_DIR ${CMAKE_BINARY_DIR}/tools/report_assets)
set(FLIP_REPORT_JS_PARTS header page plots run replay scene sweep main)
list(TRANSFORM FLIP_REPORT_JS_PARTS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/src/)
list(TRANSFORM FLIP_REPORT_JS_PARTS APPEND .js)
set(FLIP_REPORT_ASSET_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/web/report.css
  /usr/share/javascript/three/three.min.js
  /usr/share/javascript/three/examples/js/controls/OrbitControls.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/uplot/dist/uPlot.iife.min.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/uplot/dist/uPlot.min.css)
add_custom_target(flip_report_assets ALL
  COMMAND ${CMAKE_COMMAND} -DOUT=${FLIP_REPORT_ASSET_DIR}
    "-DFILES=${FLIP_REPORT_ASSET_SOURCES}" "-DJS_PARTS=${FLIP_REPORT_JS_PARTS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_assets.cmake
  COMMENT "Staging the report's assets"
  VERBATIM)
target_compile_definitions(flip_report_lib PRIVATE
  FLIP_REPORT_ASSET_DIR="${FLIP_REPORT_ASSET_DIR}")

add_executable(flip_report main.cpp)
target_link_libraries(flip_report PRIVATE flip::report flip_warnings)
add_dependencies(flip_report flip_report_assets)
set_target_properties(flip_report PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
