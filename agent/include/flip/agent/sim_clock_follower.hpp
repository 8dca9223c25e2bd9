// The agent's sim clock: the world's ticks, and while they stop (a world restart) the agent's own
// extrapolation at the scenario's real-time factor, so that the swarm flies its committed
// trajectories on (docs/runtime.md, "World and recorder restarts"). Pure: wall times are given.
#pragma once

#include <optional>

namespace flip::agent {

struct SimClockFollowerParams {
  double real_time_factor = 1.0;  // sim s per wall s (world.clock.real_time_factor)
  // Wall s without a tick before the agent keeps time itself: ticks come at tick_hz (50 Hz); a
  // loaded box or a burst of emulated loss delays them by up to a few hundred milliseconds.
  double silence_s = 1.0;
};

class SimClockFollower {
 public:
  explicit SimClockFollower(const SimClockFollowerParams& params) : params_(params) {}

  // A tick of the world at wall_s. Its time is taken unless it lies behind the extrapolated one
  // (a restarted world resumes at its own estimate): the clock never goes back.
  void onTick(double sim_time, bool running, bool lockstep, double wall_s);
  // Sim time at wall_s: the last tick's, or extrapolated from it after `silence_s` without ticks
  // while the clock runs (never in lockstep: there the world's silence holds everyone).
  double now(double wall_s);
  bool extrapolating() const { return extrapolating_; }
  int silences() const { return silences_; }  // times the ticks stopped and the agent kept time

 private:
  SimClockFollowerParams params_;
  std::optional<double> last_tick_wall_s_;
  double last_tick_sim_ = 0.0;
  double sim_ = 0.0;
  bool running_ = false;
  bool lockstep_ = false;
  bool extrapolating_ = false;
  int silences_ = 0;
};

}  // namespace flip::agent
