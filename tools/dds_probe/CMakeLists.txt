# flip_dds_probe: N processes exchanging trajectories through flip_transport; measures time to
# match, CPU, RSS, latency and delivery (docs/dds.md has the runs and their commands).
find_package(nlohmann_json 3 REQUIRED)
add_executable(flip_dds_probe main.cpp probe_child.cpp probe_parent.cpp)
target_link_libraries(flip_dds_probe PRIVATE flip::transport nlohmann_json::nlohmann_json flip_warnings)
set_target_properties(flip_dds_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
