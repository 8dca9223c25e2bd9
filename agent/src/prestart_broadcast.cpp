// The pre-start broadcast cadence.
#include "flip/agent/prestart_broadcast.hpp"

#include <algorithm>

namespace flip::agent {

PreStartBroadcast::PreStartBroadcast(int agents)
    : min_gap_s_(std::clamp(static_cast<double>(agents) / 30.0, 1.0, 4.0)) {}

bool PreStartBroadcast::due(const PreStartState& state, double now_s) {
  const double since = now_s - last_s_;
  const bool newly_complete = state.complete && !told_.complete;
  if (!newly_complete && since < kRefreshS && (state == told_ || since < min_gap_s_)) {
    return false;
  }
  last_s_ = now_s;
  told_ = state;
  return true;
}

}  // namespace flip::agent
