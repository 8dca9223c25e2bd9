# Scenario loader, overrides and writer, sweep files; the shipped scenarios/ files must load.
foreach(name loader_test override_test scenario_test loader_fuzz_test sweep_test)
  flip_add_test(NAME scenario_${name} SOURCES ${name}.cpp LIBS flip::scenario LABEL unit TIMEOUT 60)
  target_compile_definitions(scenario_${name} PRIVATE
    FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endforeach()
