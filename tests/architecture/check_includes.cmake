# Scans the source tree for includes that break the layers (run by CTest, see CMakeLists.txt):
#  1. Fast DDS, Fast CDR and the generated flip_msgs headers only in core/transport (and its
#     tests, which check the XML with Fast DDS itself);
#  2. flip/transport headers nowhere in the pure libraries: core/planning, core/protocol,
#     core/world, core/scenario, and the non-node sources of agent/, sim_world/, tools/recorder/,
#     tools/harness/ and tools/report/ (the *_node files and main.cpp are the processes' DDS side);
#  3. core/planning includes nothing of the project but core/common and itself, and no library
#     but Eigen and the standard library.
if(NOT ROOT)
  message(FATAL_ERROR "check_includes.cmake: pass -DROOT=<source tree>")
endif()

set(problems "")
file(GLOB_RECURSE sources RELATIVE ${ROOT}
  ${ROOT}/core/*.hpp ${ROOT}/core/*.cpp ${ROOT}/agent/*.hpp ${ROOT}/agent/*.cpp
  ${ROOT}/sim_world/*.hpp ${ROOT}/sim_world/*.cpp ${ROOT}/tools/*.hpp ${ROOT}/tools/*.cpp
  ${ROOT}/bench/*.hpp ${ROOT}/bench/*.cpp)

foreach(source IN LISTS sources)
  file(STRINGS ${ROOT}/${source} includes REGEX "^[ \t]*#[ \t]*include")
  set(in_transport FALSE)
  if(source MATCHES "^core/transport/")
    set(in_transport TRUE)
  endif()
  set(pure FALSE)
  if(source MATCHES "^core/(planning|protocol|world|scenario|common)/")
    set(pure TRUE)
  elseif(source MATCHES "^(agent|sim_world|tools/recorder|tools/harness|tools/report)/"
         AND NOT source MATCHES "_node[._]|main\\.cpp$")
    set(pure TRUE)
  endif()
  foreach(line IN LISTS includes)
    if(NOT in_transport AND line MATCHES "[<\"](fastdds|fastrtps|fastcdr|flip_msgs)/")
      string(APPEND problems "\n  ${source}: ${line} (Fast DDS belongs to core/transport)")
    endif()
    if(pure AND line MATCHES "[<\"]flip/(transport|participant_setup)/")
      string(APPEND problems "\n  ${source}: ${line} (a pure library includes the transport)")
    endif()
    if(source MATCHES "^core/planning/" AND line MATCHES "[<\"](flip/[a-z_]+|octomap|fcl|yaml)"
       AND NOT line MATCHES "[<\"]flip/(planning|common)/")
      string(APPEND problems "\n  ${source}: ${line} (core/planning is Eigen only)")
    endif()
  endforeach()
endforeach()

list(LENGTH sources count)
if(problems)
  message(FATAL_ERROR "layer violations:${problems}")
endif()
message(STATUS "checked the includes of ${count} sources: every layer includes only what it may")
