// The agent's sim clock: the world's clock samples, run on at the scenario's real-time factor
// between two of them (at most one sample interval past the last), and while they stop (a world
// restart) the agent's own extrapolation, so that the swarm flies its committed trajectories on
// (docs/runtime.md, "Clock"). Pure: wall times are given.
#pragma once

#include <optional>

namespace flip::agent {

struct SimClockFollowerParams {
  double real_time_factor = 1.0;  // sim s per wall s (world.clock.real_time_factor)
  // Wall s without a sample before the agent keeps time itself: samples come every 0.1 sim s
  // by default; a loaded box or a burst of emulated loss delays them by a few hundred ms.
  double silence_s = 1.0;
  // Sim s between two of the world's samples (world.clock.broadcast_hz; 0: hold each sample).
  // Between samples the clock runs on at the real-time factor, at most this far past the last
  // one, so an agent is never more than one interval ahead of a world that runs slow.
  double sample_interval_s = 0.0;
};

class SimClockFollower {
 public:
  explicit SimClockFollower(const SimClockFollowerParams& params) : params_(params) {}

  // A sample of the world's clock at wall_s. Its time is taken unless it lies behind the agent's
  // (a restarted world resumes at its own estimate): the clock never goes back. A `rate` > 0 is
  // the world's current one (world.clock.adaptive lowers it), run on from then on.
  void onTick(double sim_time, bool running, bool lockstep, double wall_s, double rate = 0.0);
  // Sim time at wall_s while the clock runs: the last sample's, run on for up to one sample
  // interval, and without bound after `silence_s` without samples. In lockstep or before the
  // run: the last sample's (there the world's silence holds everyone).
  double now(double wall_s);
  double rate() const { return params_.real_time_factor; }  // sim s per wall s, the world's latest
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
