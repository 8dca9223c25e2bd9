// The replanning grid.
#include "flip/agent/replan_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace flip::agent {

void ReplanSchedule::advanceAfter(double now) {
  last_s_ = now;
  next_s_ = (std::floor((now - phase_s_) / period_s_) + 1.0) * period_s_ + phase_s_;
}

void ReplanSchedule::expedite(double now, double min_gap_s) {
  next_s_ = std::min(next_s_, std::max(now, last_s_ + min_gap_s));
}

}  // namespace flip::agent
