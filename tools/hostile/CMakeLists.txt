# flip_hostile: publishes malformed trajectories on a run's domain (integration tests check that
# nothing crashes and that the receivers' rejection counters rise).
add_executable(flip_hostile main.cpp hostile_samples.cpp)
target_link_libraries(flip_hostile PRIVATE flip::transport flip_warnings)
set_target_properties(flip_hostile PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
