# A scenario command from flip_world to the agents on rt/flip/commands (/flip/commands), reliable,
# transient local. Frame: world, metres. Time base: simulation clock seconds.
# Wire twin of idl/flip_msgs/Command.idl.
uint8 KIND_START = 1
uint8 KIND_GOAL_CHANGE = 2
uint8 KIND_FORMATION_CHANGE = 3
uint8 KIND_FAULT = 4
uint8 KIND_STOP = 5
uint32 ALL_AGENTS = 4294967295

uint32 seq                  # command counter of the publisher, strictly increasing
uint8 kind                  # KIND_*
float64 sim_time            # s: when the command takes effect
uint32 target               # agent id, or ALL_AGENTS
float64[3] goal             # KIND_GOAL_CHANGE: m, new goal of the formation centroid
float64[<=3072] formation    # KIND_FORMATION_CHANGE: x, y, z (m, centroid frame) per agent by id
Fault fault                 # KIND_FAULT: the fault (Fault.msg)
int64 wall_stamp_ns         # ns since the Unix epoch at publish
