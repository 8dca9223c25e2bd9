// Urgent plans and their repeats.
#include "flip/agent/broadcast_repeats.hpp"

#include <algorithm>

#include "flip/planning/prediction.hpp"

namespace flip::agent {

namespace {
constexpr double kDivergenceStepS = 0.05;  // s between the compared samples
}  // namespace

bool isUrgentChange(const planning::Trajectory& previous, const planning::Trajectory& next,
                    double now, double window_s, double deviation_m) {
  if (previous.empty()) return false;
  return planning::maxDivergence(previous, next, now, now + window_s, kDivergenceStepS) >
         deviation_m;
}

void BroadcastRepeats::published(double now, bool urgent) {
  if (!urgent || count_ <= 0) return;
  left_ = count_;
  next_s_ = now + interval_s_;
}

void BroadcastRepeats::repeated(double now) {
  left_ = std::max(0, left_ - 1);
  next_s_ = now + interval_s_;
}

}  // namespace flip::agent
