# The dependency arrows, checked: the pure libraries never link the DDS transport (configure-time
# rule) and no source outside core/transport includes a Fast DDS header (a unit test that scans
# the tree, tests/architecture/check_includes.cmake).
foreach(pure flip_planning flip_protocol flip_world flip_scenario flip_agent_lib flip_sim_world
    flip_recorder_lib flip_harness flip_sweep_lib flip_report_lib)
  get_target_property(links ${pure} LINK_LIBRARIES)
  foreach(link IN LISTS links)
    if(link MATCHES "transport|fastrtps|fastcdr|flip_msgs")
      message(FATAL_ERROR "${pure} links ${link}: pure libraries must not depend on DDS")
    endif()
  endforeach()
endforeach()

add_test(NAME ArchitectureTest.SourcesIncludeOnlyTheirLayers
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(ArchitectureTest.SourcesIncludeOnlyTheirLayers
  PROPERTIES LABELS unit TIMEOUT 60)
