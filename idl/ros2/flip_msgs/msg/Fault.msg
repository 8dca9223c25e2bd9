# One fault the world assigns to an agent (inside Command, KIND_FAULT). Only the fields of its kind
# are used; the others are 0. Frame: world, metres. Time base: simulation clock seconds.
# Wire twin of idl/flip_msgs/Fault.idl.
uint8 KIND_HOVER = 1
uint8 KIND_DRIFT = 2
uint8 KIND_WANDER = 3
uint8 KIND_IGNORE_FORMATION = 4
uint8 KIND_SILENT = 5
uint8 KIND_CRASH = 6

uint8 kind                  # KIND_*
float64 duration_s          # s of sim time from Command.sim_time; 0 = until the run ends
float64[3] drift_velocity_mps  # KIND_DRIFT: m/s, the constant velocity
float64 wander_speed_mps    # KIND_WANDER: m/s, speed of each hop
float64 wander_radius_m     # KIND_WANDER: m, radius of the disc around where the fault began
uint64 wander_seed          # KIND_WANDER: stream of the hop targets
