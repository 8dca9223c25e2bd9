# Cumulative network counters of one FLIP process (its emulated network and sample validation),
# embedded in every Trajectory. Wire twin of idl/flip_msgs/NetworkStats.idl: keep the field order.
uint64 datagrams_received   # UDP datagrams that reached the process's transport, all senders
uint64 datagrams_dropped    # of those, dropped by the emulated network (random + burst loss)
uint64 datagrams_delayed    # of those, held back by the emulated latency
float64 delay_mean_ms       # ms, mean emulated delay over the delayed datagrams (0 if none)
uint64 samples_accepted     # DDS samples that passed validation, all topics
uint64 samples_rejected     # DDS samples dropped by validation, all topics and reasons
