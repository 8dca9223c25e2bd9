# One agent's committed piecewise-quintic (MINCO) trajectory and the statistics of the replan that
# produced it. DDS topic rt/flip/trajectory (ROS 2 name /flip/trajectory), best effort, volatile.
# Frame: world, metres, z up. Time base: simulation clock seconds (/flip/clock), not wall time.
# Wire twin of idl/flip_msgs/Trajectory.idl. FLIP keys this topic by agent_id; a .msg cannot say
# so, and Fast DDS does not match keyed with unkeyed endpoints: use keyed/msg/Trajectory.idl
# (ROS 2 Jazzy or newer with rmw_fastrtps) to receive it. See README.md.

# plan_status values (the planner's status code)
uint8 PLAN_OK = 0                  # a new, validated trajectory
uint8 PLAN_HOLDING = 1             # at the goal: a validated hold
uint8 PLAN_INVALID_INPUT = 2       # failures 2-7: the plan was rejected (the agent then falls to 8-10)
uint8 PLAN_OPTIMIZER_FAILED = 3
uint8 PLAN_NON_FINITE = 4
uint8 PLAN_LIMITS_VIOLATED = 5
uint8 PLAN_OBSTACLE_COLLISION = 6
uint8 PLAN_AGENT_COLLISION = 7
uint8 PLAN_WITHOUT_FORMATION = 8   # the plan with formation failed its check, one without passed
uint8 PLAN_STOPPING = 9            # no plan passed: a stop from the current state, then a hold
uint8 PLAN_CONTINUING = 10         # no new plan passed: the committed remainder still does, kept

uint32 agent_id             # sending agent, 0 .. agent_count-1
uint32 seq                  # publication counter of this agent, strictly increasing
float64 stamp               # s, sim clock: when the replan that made this trajectory began
int64 wall_stamp_ns         # ns since the Unix epoch at publish (for message ages only)
float64 start_time          # s, sim clock: absolute start of piece 0
float64[<=64] durations      # s, one per piece (M >= 1), each in [1e-3, 1e3]
# 18 M values: the (6M x 3) coefficient matrix row-major; element (6i+k, axis) at 18i + 3k + axis
# is the coefficient of t^k (ascending powers) of piece i, t local to the piece. Units m / s^k.
float64[<=1152] coefficients
uint8 plan_status           # 0 = success, else the planner's failure code
uint32 iterations           # optimiser iterations
float64 plan_time_ms        # ms, wall time of the whole replan
float64 ofps_time_ms        # ms, wall time in OFPS registration
uint32 inliers              # neighbour trajectories accepted as inliers
uint32 neighbours           # neighbour trajectories considered
NetworkStats network        # the sending process's network counters at publish
