# Ground truth of every agent at one simulation tick, published by flip_world on
# rt/flip/ground_truth (/flip/ground_truth), best effort. Wire twin of idl/flip_msgs/GroundTruth.idl.
float64 sim_time            # s, sim clock
uint64 tick                 # the clock tick of this sample
int64 wall_stamp_ns         # ns since the Unix epoch at publish
AgentState[<=1024] agents    # every agent, ascending id
