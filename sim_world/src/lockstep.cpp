// The lockstep gate at replanning instants.
#include "flip/sim_world/lockstep.hpp"

#include <cmath>

namespace flip::sim_world {

const char* toString(GateState state) {
  switch (state) {
    case GateState::kOpen:
      return "open";
    case GateState::kHolding:
      return "holding";
    case GateState::kTimedOut:
      return "timed_out";
  }
  return "unknown";
}

double LockstepGate::instantAt(double t, double step) const {
  const double period = params_.replan_period_s;
  if (!(period > 0.0) || !(step > 0.0) || !std::isfinite(t) || t < -1e-9) {
    return std::nan("");
  }
  const double instant = std::floor((t + 1e-9) / period) * period;
  return instant > t - step + 1e-9 ? instant : std::nan("");
}

void LockstepGate::arm(double instant, double wall_now) {
  armed_ = true;
  instant_ = instant;
  since_ = wall_now;
  ++instants_;
}

GateState LockstepGate::poll(const std::vector<GateAgent>& agents, double wall_now) {
  if (!armed_) {
    return GateState::kOpen;
  }
  waiting_ = 0;
  for (const GateAgent& a : agents) {
    if (a.awaited && a.stamp < instant_ - 1e-6) {
      ++waiting_;
    }
  }
  const double waited = wall_now - since_;
  if (waiting_ == 0) {
    armed_ = false;
    waited_s_ += waited;
    return GateState::kOpen;
  }
  if (waited >= params_.max_wait_s) {
    armed_ = false;
    waited_s_ += waited;
    ++timeouts_;
    return GateState::kTimedOut;
  }
  return GateState::kHolding;
}

}  // namespace flip::sim_world
