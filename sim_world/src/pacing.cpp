// Tick deadlines, achieved rate and the log-line budget.
#include "flip/sim_world/pacing.hpp"

#include <algorithm>

namespace flip::sim_world {

double TickPacer::next(double now) {
  ++ticks_;
  if (!started_) {
    started_ = true;
    deadline_ = now + params_.period_s;
    return deadline_;
  }
  deadline_ += params_.period_s;
  if (now > deadline_ + std::max(params_.max_lag_s, params_.period_s)) {
    ++late_;
    deadline_ = now;
  }
  return deadline_;
}

void TickPacer::restart(double now) {
  started_ = true;
  deadline_ = now;
}

void RateMeter::start(double wall, double sim) {
  wall0_ = window_wall_ = wall;
  sim0_ = window_sim_ = sim;
}

double RateMeter::window(double wall, double sim) {
  const double dw = wall - window_wall_;
  const double rate = dw > 0.0 ? (sim - window_sim_) / dw : 0.0;
  window_wall_ = wall;
  window_sim_ = sim;
  return rate;
}

double RateMeter::overall(double wall, double sim) const {
  const double dw = wall - wall0_;
  return dw > 0.0 ? (sim - sim0_) / dw : 0.0;
}

bool LineBudget::allow(double now) {
  if (started_) {
    tokens_ = std::min(burst_, tokens_ + (now - last_) * per_s_);
  }
  started_ = true;
  last_ = now;
  if (tokens_ >= 1.0) {
    tokens_ -= 1.0;
    return true;
  }
  ++suppressed_;
  return false;
}

}  // namespace flip::sim_world
