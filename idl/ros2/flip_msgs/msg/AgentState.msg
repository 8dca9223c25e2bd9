# One agent's ground-truth state at one tick (element of GroundTruth). Frame: world, metres, z up.
# Wire twin of idl/flip_msgs/AgentState.idl.
uint8 FLAG_ABNORMAL = 1     # a fault is active on this agent
uint8 FLAG_DOWN = 2         # its process is gone
uint8 FLAG_COLLIDING = 4    # in collision at this tick

uint32 id                   # agent id
float64[3] position         # m
float64[3] velocity         # m/s
uint8 flags                 # FLAG_* bits; 0 = a normal, healthy agent
