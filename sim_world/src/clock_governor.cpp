// The clock rate the agents' plans can keep up with.
#include "flip/sim_world/clock_governor.hpp"

#include <algorithm>

namespace flip::sim_world {

namespace {
constexpr double kLowestStep = 0.7;  // at most 30 % slower per window
constexpr double kDownMargin = 0.8;  // aim a little under the lead
constexpr double kRaise = 1.25;      // back up by a quarter per window
constexpr double kRaiseBelow = 0.5;  // ... once plans take under half the lead
// Late windows in a row before the rate goes down: the first plans of a flight (from a hover,
// every agent at once) are a burst, not an overload (120 agents at real time: one late window,
// then 16 s back up to the asked rate).
constexpr int kLateWindows = 2;
}  // namespace

ClockGovernor::ClockGovernor(const ClockGovernorParams& params)
    : params_(params), rate_(params.asked_rate) {}

void ClockGovernor::onPlan(double plan_wall_s) {
  if (!(plan_wall_s > 0.0)) return;  // not a plan (a hover, a stop, a repeat)
  plan_sum_s_ += plan_wall_s;
  ++plans_;
}

bool ClockGovernor::update(double wall_s) {
  if (window_end_s_ < 0.0) window_end_s_ = wall_s + params_.window_s;
  if (wall_s < window_end_s_) return false;
  window_end_s_ = wall_s + params_.window_s;
  if (plans_ == 0) return false;
  const double late_s = plan_sum_s_ / static_cast<double>(plans_) * rate_;
  plan_sum_s_ = 0.0;
  plans_ = 0;
  const double before = rate_;
  late_windows_ = late_s > params_.lead_s ? late_windows_ + 1 : 0;
  if (late_windows_ >= kLateWindows) {
    rate_ *= std::max(kLowestStep, kDownMargin * params_.lead_s / late_s);
    ++slowdowns_;
  } else if (late_s < kRaiseBelow * params_.lead_s) {
    rate_ *= kRaise;
  }
  rate_ = std::clamp(rate_, params_.min_rate_fraction * params_.asked_rate, params_.asked_rate);
  return rate_ != before;
}

}  // namespace flip::sim_world
