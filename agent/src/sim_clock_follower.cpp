// The world's ticks, extrapolated at the real-time factor while they are missing.
#include "flip/agent/sim_clock_follower.hpp"

#include <algorithm>

namespace flip::agent {

void SimClockFollower::onTick(double sim_time, bool running, bool lockstep, double wall_s) {
  last_tick_wall_s_ = wall_s;
  last_tick_sim_ = std::max(sim_time, sim_);
  sim_ = last_tick_sim_;
  running_ = running;
  lockstep_ = lockstep;
  extrapolating_ = false;
}

double SimClockFollower::now(double wall_s) {
  if (!last_tick_wall_s_ || !running_ || lockstep_) return sim_;
  const double silent = wall_s - *last_tick_wall_s_;
  if (silent < params_.silence_s) return sim_;
  if (!extrapolating_) ++silences_;
  extrapolating_ = true;
  sim_ = std::max(sim_, last_tick_sim_ + params_.real_time_factor * silent);
  return sim_;
}

}  // namespace flip::agent
