# The one participant set-up of every process: the scenario's run layout, endpoint discovery and
# network section as a transport::ParticipantConfig (participantConfigFor).
add_library(flip_participant_setup STATIC src/participant_setup.cpp)
add_library(flip::participant_setup ALIAS flip_participant_setup)
target_include_directories(flip_participant_setup PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_participant_setup
  PUBLIC flip::scenario flip::transport flip::security flip::protocol flip::common
  PRIVATE flip_warnings)
set_target_properties(flip_participant_setup PROPERTIES POSITION_INDEPENDENT_CODE ON)
