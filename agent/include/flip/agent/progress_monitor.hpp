// Whether an agent is getting anywhere (docs/runtime.md, "Stalls"): stalled when its distance to
// its goal has not shrunk by progress_m within window_s while it is farther than goal_m from it,
// as in a dense forest's cul-de-sac. A stalled agent detours for detour_s (PlannerInput::detour:
// a guide path to the goal itself, no formation), then is judged afresh. Pure, sim time.
#pragma once

#include <cstdint>

namespace flip::agent {

struct ProgressParams {
  double window_s = 6.0;    // s without progress before a stall
  double progress_m = 0.5;  // m the distance to the goal must shrink to count as progress
  double goal_m = 0.5;      // m: closer than this to the goal, nothing is a stall
  double detour_s = 6.0;    // s a detour lasts
};

class ProgressMonitor {
 public:
  explicit ProgressMonitor(const ProgressParams& params = {}) : params_(params) {}

  // At sim time t, `distance` (m) from the goal: true while the agent should detour.
  bool update(double t, double distance);
  // The goal moved: progress is measured afresh from the next update.
  void reset() { started_ = false; }
  std::uint64_t stalls() const { return stalls_; }

 private:
  ProgressParams params_;
  bool started_ = false;
  double best_ = 0.0;           // m: the distance when progress was last made
  double since_ = 0.0;          // s: when progress was last made
  double detour_until_ = -1.0;  // s
  std::uint64_t stalls_ = 0;
};

}  // namespace flip::agent
