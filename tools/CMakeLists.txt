# Tools, executables in build/tools/. launch: flip_launch, the `./flip run` supervisor. recorder:
# flip_recorder. hostile: the malformed-sample publisher. dds_probe: the Fast DDS scale probe.
# harness: flip_demo (the in-process check).
add_subdirectory(launch)
add_subdirectory(recorder)
add_subdirectory(hostile)
add_subdirectory(dds_probe)
add_subdirectory(harness)
