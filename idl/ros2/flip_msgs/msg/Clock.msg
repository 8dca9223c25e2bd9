# FLIP simulation clock, published by flip_world at world.clock.broadcast_hz (every tick in
# lockstep) on rt/flip/clock (/flip/clock), best effort. Every sim-time field of the other messages uses this time base (s since clock creation).
# Wire twin of idl/flip_msgs/Clock.idl.
float64 sim_time            # s, simulation time of this tick
uint64 tick                 # sample counter, +1 per published sample
float64 step                # s of simulation time per tick
float64 rate                # target real-time factor (sim s per wall s)
bool running                # false before the start command and after stop or pause
bool lockstep               # true: the world advances only when every agent finished its step
int64 wall_stamp_ns         # ns since the Unix epoch at publish
