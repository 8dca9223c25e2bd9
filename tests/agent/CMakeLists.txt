flip_add_test(NAME agent_motion_test SOURCES motion_test.cpp LIBS flip_agent_lib LABEL unit)
