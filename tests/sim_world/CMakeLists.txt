# flip_world's tests: the pure parts (label unit, one file per module, one executable) and the
# real flip_world process against agents and a recorder played by the test (label dds).
flip_add_test(NAME sim_world_unit_test
  SOURCES agent_tracks_test.cpp collision_tracker_test.cpp finish_test.cpp lockstep_test.cpp
          options_test.cpp pacing_test.cpp clock_governor_test.cpp readiness_test.cpp schedule_test.cpp
          placement_check_test.cpp world_checkpoint_test.cpp world_map_test.cpp world_sim_test.cpp
  LIBS flip::sim_world
  TIMEOUT 60)

flip_add_test(NAME sim_world_dds_test SOURCES world_process_dds_test.cpp
  LIBS flip::sim_world flip::transport flip::launch LABEL dds TIMEOUT 120)
add_dependencies(sim_world_dds_test flip_world_process)
target_compile_definitions(sim_world_dds_test PRIVATE
  FLIP_WORLD_EXE="$<TARGET_FILE:flip_world_process>")
