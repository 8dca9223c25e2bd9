# Tools, executables in build/tools/. launch: flip_launch, the `./flip run` supervisor. sweep:
# flip_sweep, `./flip sweep`. recorder:
# flip_recorder. hostile: the malformed-sample publisher. dds_probe: the Fast DDS scale probe.
# cyclone_probe: a Cyclone DDS reader of a run's trajectories. harness: flip_demo (the in-process
# check).
add_subdirectory(launch)
add_subdirectory(sweep)
add_subdirectory(report)
add_subdirectory(recorder)
add_subdirectory(hostile)
add_subdirectory(dds_probe)
add_subdirectory(cyclone_probe)
add_subdirectory(harness)
