// The replanning grid.
#include "flip/agent/replan_schedule.hpp"

#include <cmath>

namespace flip::agent {

void ReplanSchedule::advanceAfter(double now) {
  next_s_ = (std::floor((now - phase_s_) / period_s_) + 1.0) * period_s_ + phase_s_;
}

}  // namespace flip::agent
