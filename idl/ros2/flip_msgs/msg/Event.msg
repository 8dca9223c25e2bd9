# A run event from flip_world on rt/flip/events (/flip/events), reliable. Frame: world, metres.
# Time base: simulation clock seconds. Wire twin of idl/flip_msgs/Event.idl.
uint8 KIND_COLLISION_OBSTACLE = 1
uint8 KIND_COLLISION_AGENT = 2
uint8 KIND_FAULT_START = 3
uint8 KIND_FAULT_END = 4
uint8 KIND_AGENT_UP = 5
uint8 KIND_AGENT_DOWN = 6
uint32 NO_AGENT = 4294967295

uint32 seq                  # event counter of the publisher, strictly increasing
uint8 kind                  # KIND_*
float64 sim_time            # s: when it happened
float64 end_time            # s: when it ended (= sim_time if unknown)
uint32 agent_id             # the agent concerned
uint32 other_id             # KIND_COLLISION_AGENT: the other agent; else NO_AGENT
uint8 fault_kind            # KIND_FAULT_*: the fault's kind (Fault KIND_*); else 0
float64[3] position         # m: where it happened
float64 value               # collisions: penetration depth in m; else 0
int64 wall_stamp_ns         # ns since the Unix epoch at publish
string<=256 detail          # free text, at most 256 characters
