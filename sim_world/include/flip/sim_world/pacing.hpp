// Real-time pacing of the world's ticks (sleep until each tick's wall deadline; a world that fell
// behind starts afresh instead of catching up in a burst), the achieved real-time factor, and a
// token bucket for rate-limited log lines. Pure: wall times (s, any monotonic origin) come in.
#pragma once

#include <cstdint>

namespace flip::sim_world {

struct PacerParams {
  double period_s = 0.02;  // wall s per tick: 1 / (tick_hz * real_time_factor)
  // Wall s a tick may fall behind its deadline and still be made up (the next ticks run back to
  // back): absorbs the world's descheduling on a machine shared with the swarm. Behind by more,
  // the schedule restarts (a late tick) and the lost time is not made up (docs/runtime.md).
  double max_lag_s = 0.25;
};

class TickPacer {
 public:
  explicit TickPacer(const PacerParams& params) : params_(params) {}

  // The wall deadline of the next tick, given that the previous tick is done at `now`: one
  // period after the previous deadline; but `now` when that is more than max(max_lag_s, one
  // period) ago (the schedule restarts here, counted as a late tick), so no burst of ticks
  // follows a stall.
  double next(double now);
  // Restarts the schedule: the next tick is due at `now` (after a lockstep hold).
  void restart(double now);
  // A new wall period from the next tick on (the clock's rate changed).
  void setPeriod(double period_s) { params_.period_s = period_s; }

  double period() const { return params_.period_s; }
  uint64_t ticks() const { return ticks_; }
  uint64_t lateTicks() const { return late_; }

 private:
  PacerParams params_;
  double deadline_ = 0.0;
  bool started_ = false;
  uint64_t ticks_ = 0;
  uint64_t late_ = 0;
};

// Achieved real-time factor: sim seconds per wall second, over the run and over the last window.
class RateMeter {
 public:
  void start(double wall, double sim);
  // Sim s per wall s since the last window() call (or start); starts a new window.
  double window(double wall, double sim);
  double overall(double wall, double sim) const;  // since start()

 private:
  double wall0_ = 0.0, sim0_ = 0.0;
  double window_wall_ = 0.0, window_sim_ = 0.0;
};

// At most `burst` lines at once and `per_s` lines per second on average; the rest are counted.
class LineBudget {
 public:
  LineBudget(double per_s, double burst) : per_s_(per_s), burst_(burst), tokens_(burst) {}
  bool allow(double now);  // consumes a token when one is left
  uint64_t suppressed() const { return suppressed_; }

 private:
  double per_s_, burst_, tokens_;
  double last_ = 0.0;
  bool started_ = false;
  uint64_t suppressed_ = 0;
};

}  // namespace flip::sim_world
