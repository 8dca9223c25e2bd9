// The world's clock samples, run on at the real-time factor between and without them.
#include "flip/agent/sim_clock_follower.hpp"

#include <algorithm>

namespace flip::agent {

void SimClockFollower::onTick(double sim_time, bool running, bool lockstep, double wall_s,
                              double rate) {
  last_tick_wall_s_ = wall_s;
  if (rate > 0.0) params_.real_time_factor = rate;
  // Anchored on the world's time, not on the agent's: a lead never grows from sample to sample.
  last_tick_sim_ = sim_time;
  sim_ = std::max(sim_time, sim_);
  running_ = running;
  lockstep_ = lockstep;
  extrapolating_ = false;
}

double SimClockFollower::now(double wall_s) {
  if (!last_tick_wall_s_ || !running_ || lockstep_) return sim_;
  const double silent = wall_s - *last_tick_wall_s_;
  const double run_on = params_.real_time_factor * silent;
  if (silent < params_.silence_s) {
    sim_ = std::max(sim_, last_tick_sim_ + std::min(run_on, params_.sample_interval_s));
    return sim_;
  }
  if (!extrapolating_) ++silences_;
  extrapolating_ = true;
  sim_ = std::max(sim_, last_tick_sim_ + run_on);
  return sim_;
}

}  // namespace flip::agent
