// When the flight is over (docs/runtime.md, World: End): at duration_s of sim time, or earlier
// once every normal agent has stayed near its goal for a while and nothing is scheduled any more.
#pragma once

#include "flip/protocol/messages.hpp"
#include "flip/sim_world/schedule.hpp"

#include <limits>
#include <vector>

namespace flip::sim_world {

struct FinishParams {
  double duration_s = 60.0;       // s of sim time: the scenario's duration_s
  double goal_tolerance_m = 0.5;  // m: an agent this close to its goal counts as there
  double hold_s = 2.0;            // s of sim time every normal agent must stay there
};

enum class FinishReason {
  kNotYet,        // keep flying
  kDuration,      // duration_s reached
  kGoalsReached,  // every normal agent held its goal for hold_s (and nothing is pending)
};
const char* toString(FinishReason reason);

class FinishCondition {
 public:
  explicit FinishCondition(const FinishParams& params) : params_(params) {}

  // `agents`: this tick's ground truth (flags set); normal agents are neither abnormal nor down.
  // `schedule_pending`: a command or fault is still to come (then only the duration ends it).
  // With no normal agent only the duration ends the run.
  FinishReason update(double now, const std::vector<protocol::AgentState>& agents,
                      const Goals& goals, bool schedule_pending);
  // Sim time since when every normal agent has been at its goal (NaN when they are not).
  double atGoalSince() const { return at_goal_since_; }

 private:
  FinishParams params_;
  double at_goal_since_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace flip::sim_world
