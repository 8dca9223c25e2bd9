# core/participant_setup: the scenario as every process's ParticipantConfig.
flip_add_test(NAME participant_setup_test SOURCES participant_setup_test.cpp
              LIBS flip::participant_setup)
