# flip::agent's pure parts: mission and faults, schedules, motions, the obstacle field.
flip_add_test(NAME agent_test
  SOURCES broadcast_repeats_test.cpp fault_state_test.cpp mission_test.cpp motion_test.cpp obstacle_field_test.cpp options_test.cpp
          prestart_broadcast_test.cpp progress_monitor_test.cpp replan_schedule_test.cpp
          part_exit_test.cpp sim_clock_follower_test.cpp
  LIBS flip::agent)

# The agent's file I/O: the per-host distance field cache (temporary directories only).
flip_add_test(NAME agent_esdf_cache_test SOURCES esdf_cache_test.cpp
  LIBS flip_agent_io flip_test_support)
