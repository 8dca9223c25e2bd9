# flip::agent's pure parts: mission and faults, schedules, motions, the obstacle field.
flip_add_test(NAME agent_test
  SOURCES broadcast_repeats_test.cpp fault_state_test.cpp mission_test.cpp motion_test.cpp obstacle_field_test.cpp options_test.cpp
          prestart_broadcast_test.cpp progress_monitor_test.cpp replan_schedule_test.cpp
          part_exit_test.cpp sim_clock_follower_test.cpp
  LIBS flip::agent)
