// When the agent sends its latest trajectory sample again (docs/runtime.md, "Repeats and
// conflicts"). Best-effort samples are lost in bursts; a receiver that misses a plan keeps
// predicting the agent by the one before, which is harmless while plans follow each other
// smoothly and dangerous when a plan breaks off (a stop, an evasive move, a detour). Pure.
#pragma once

#include "flip/planning/trajectory.hpp"

namespace flip::agent {

// True when receivers still holding `previous` would misplace an agent flying `next` by more than
// `deviation_m` at some time in [now, now + window_s]. The first broadcast (no previous) is not.
bool isUrgentChange(const planning::Trajectory& previous, const planning::Trajectory& next,
                    double now, double window_s, double deviation_m);

class BroadcastRepeats {
 public:
  // `count` repeats per urgent publication, `interval_s` of sim time apart.
  BroadcastRepeats(int count, double interval_s) : count_(count), interval_s_(interval_s) {}

  // After a publication at `now`. An urgent one arms `count` repeats of the latest sample, the
  // first one interval_s later; an ordinary one leaves the remaining repeats running (they then
  // carry the newest sample, which supersedes the urgent one).
  void published(double now, bool urgent);
  bool due(double now) const { return left_ > 0 && now + 1e-9 >= next_s_; }
  void repeated(double now);  // a repeat was sent at `now`
  int left() const { return left_; }

 private:
  int count_;
  double interval_s_;
  int left_ = 0;
  double next_s_ = 0.0;
};

}  // namespace flip::agent
