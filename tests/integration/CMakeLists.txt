# Multi-process flights through the real launcher: one OS process per agent, world and recorder.
# Serial (they load both cores), each with its own timeout.
find_package(nlohmann_json 3 REQUIRED)
add_executable(integration_flight_test flight_test.cpp)
target_link_libraries(integration_flight_test PRIVATE flip_test_support flip::protocol
  nlohmann_json::nlohmann_json flip_warnings)
target_compile_definitions(integration_flight_test PRIVATE
  FLIP_LAUNCH_BIN="$<TARGET_FILE:flip_launch>"
  FLIP_HOSTILE_BIN="$<TARGET_FILE:flip_hostile>"
  FLIP_CYCLONE_PROBE_BIN="$<TARGET_FILE:flip_cyclone_probe>"
  FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(integration_flight_test flip_launch flip_world_process flip_recorder flip_agent
  flip_hostile flip_cyclone_probe)
gtest_discover_tests(integration_flight_test
  PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL TRUE
  DISCOVERY_TIMEOUT 60)

# The secured flight (./flip run --secure) with outsiders in this test process: plain and
# foreign-CA participants must neither read trajectories nor command the swarm, and the Cyclone
# DDS probe reads nothing.
add_executable(integration_secured_flight_test secured_flight_test.cpp)
target_link_libraries(integration_secured_flight_test PRIVATE flip_test_support
  flip::participant_setup flip::security flip::transport nlohmann_json::nlohmann_json flip_warnings)
target_compile_definitions(integration_secured_flight_test PRIVATE
  FLIP_LAUNCH_BIN="$<TARGET_FILE:flip_launch>"
  FLIP_CYCLONE_PROBE_BIN="$<TARGET_FILE:flip_cyclone_probe>"
  FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(integration_secured_flight_test flip_launch flip_world_process flip_recorder
  flip_agent flip_cyclone_probe)
# Labelled secured_flight (not integration): `./flip test` leaves them out (a known start-up stall,
# docs/dds.md "Secured runs"); `./flip test -L secured_flight` runs them.
gtest_discover_tests(integration_secured_flight_test
  PROPERTIES LABELS secured_flight TIMEOUT 400 RUN_SERIAL TRUE
  DISCOVERY_TIMEOUT 60)

# The cheapest cell of each shipped experiment sweep, through flip_sweep (docs/results.md).
add_executable(integration_sweep_flight_test sweep_flight_test.cpp)
target_link_libraries(integration_sweep_flight_test PRIVATE flip_test_support
  nlohmann_json::nlohmann_json flip_warnings)
target_compile_definitions(integration_sweep_flight_test PRIVATE
  FLIP_SWEEP_BIN="$<TARGET_FILE:flip_sweep>"
  FLIP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(integration_sweep_flight_test flip_sweep flip_launch flip_world_process
  flip_recorder flip_agent)
gtest_discover_tests(integration_sweep_flight_test
  PROPERTIES LABELS integration TIMEOUT 500 RUN_SERIAL TRUE
  DISCOVERY_TIMEOUT 60)

# One run across three hosts: network namespaces as hosts, 3 x 7 agents through
# flip_launch run --hosts (needs root; CI runs as root). Creates and removes its namespaces.
add_test(NAME integration_netns_three_hosts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_hosts_test.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(integration_netns_three_hosts PROPERTIES
  LABELS integration TIMEOUT 400 RUN_SERIAL TRUE)
