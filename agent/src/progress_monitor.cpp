// Stall detection on the distance to the goal.
#include "flip/agent/progress_monitor.hpp"

namespace flip::agent {

bool ProgressMonitor::update(double t, double distance) {
  if (!started_ || distance <= best_ - params_.progress_m) {
    started_ = true;
    best_ = distance;
    since_ = t;
  } else if (distance > params_.goal_m && t - since_ >= params_.window_s && t >= detour_until_) {
    ++stalls_;
    detour_until_ = t + params_.detour_s;
    best_ = distance;  // the detour is judged by progress from here
    since_ = t;
  }
  return t < detour_until_;
}

}  // namespace flip::agent
