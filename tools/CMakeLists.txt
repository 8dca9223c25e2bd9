# Tools: each folder is added when present (owners add their folder to this list).
# launch: flip_launch, the `./flip run` supervisor. recorder: flip_recorder. hostile: the
# malformed-sample publisher. dds_probe: the Fast DDS scale probe. harness: flip_demo (the
# in-process check). Executables go to build/tools/.
foreach(tool launch recorder hostile dds_probe harness report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
