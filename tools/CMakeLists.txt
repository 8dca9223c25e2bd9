# Tools: each folder is added when present (owners add their folder to this list).
# launch: flip_launch, the `./flip run` supervisor. recorder: flip_recorder. hostile: the
# malformed-sample publisher. demo: flip_demo. Executables go to build/tools/.
foreach(tool launch recorder hostile demo report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
