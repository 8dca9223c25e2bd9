// The clock's rate when the agents cannot plan at the asked one (world.clock.adaptive). A plan made
// at sim time t starts at t + lead; taking longer than the lead in sim time, it starts before it
// is sent, and its neighbours plan against trajectories that much older. On a machine too small
// for the swarm that is what collides (docs/runtime.md, "Clock"). So over each window the mean
// wall time of the plans heard, times the rate, is compared with the lead: above it in two
// windows in a row the rate goes down in proportion (at most 30 % per window), below half of it
// back up by a quarter, never above the asked rate. Pure.
#pragma once

#include <cstdint>

namespace flip::sim_world {

struct ClockGovernorParams {
  double asked_rate = 1.0;          // world.clock.real_time_factor
  double lead_s = 0.1;              // sim s between a plan's instant and its start (replan_lead_s)
  double window_s = 2.0;            // wall s over which plan times are averaged
  double min_rate_fraction = 0.05;  // the rate never goes below this fraction of the asked one
};

class ClockGovernor {
 public:
  explicit ClockGovernor(const ClockGovernorParams& params);

  // A plan heard from an agent, made in `plan_wall_s` wall seconds.
  void onPlan(double plan_wall_s);
  // Closes the window when `wall_s` is past its end; returns true when the rate changed.
  bool update(double wall_s);
  double rate() const { return rate_; }
  uint64_t slowdowns() const { return slowdowns_; }

 private:
  ClockGovernorParams params_;
  double rate_;
  double window_end_s_ = -1.0;
  double plan_sum_s_ = 0.0;
  uint64_t plans_ = 0;
  int late_windows_ = 0;  // in a row
  uint64_t slowdowns_ = 0;
};

}  // namespace flip::sim_world
