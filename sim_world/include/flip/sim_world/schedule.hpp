// What the world does at scenario times: fault windows (Command{kFault} to one agent, fault start
// and end events) and timed goal and formation changes, from a loaded scenario; the current goals.
#pragma once

#include "flip/common/result.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/scenario/scenario.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace flip::sim_world {

inline constexpr double kForever = std::numeric_limits<double>::infinity();

// One fault of one agent: active on [start_s, end_s).
struct FaultWindow {
  uint32_t agent = 0;
  double start_s = 0.0;
  double end_s = kForever;  // kForever: to the end of the run (a crash always is)
  protocol::Fault fault;    // as the agent gets it: duration_s and wander_seed filled in
  bool activeAt(double t) const { return t >= start_s && t < end_s; }
  protocol::FaultKind kind() const { return fault.kind; }
};

// The world's window of a scenario fault: the fault's one mapping from file to wire. Its duration
// is until_s - at_s (0 = forever; a crash always is) and a wander gets a seed from the scenario
// seed, the agent and `index` (the fault's place in the file).
FaultWindow faultWindow(const scenario::FaultSpec& spec, uint64_t scenario_seed, size_t index);

// The Command{kFault} that starts `fault` (target: its agent).
protocol::Command faultCommand(const FaultWindow& fault);

struct Schedule {
  std::vector<FaultWindow> faults;          // sorted by start_s
  std::vector<protocol::Command> commands;  // kGoalChange / kFormationChange, by sim_time
};

// The scenario's faults and commands. A command with both a goal and a formation gives a goal
// change and then a formation change at the same time. Errors name the command whose formation
// cannot be made ("commands[1].formation: ..."); a scenario the loader accepted has none.
Result<Schedule> buildSchedule(const scenario::Scenario& scenario);

// A fault starting or ending at a tick.
struct FaultTransition {
  bool start = true;  // false: it ended
  FaultWindow fault;
};

// Issues the schedule once, in time order, as sim time advances.
class ScheduleRunner {
 public:
  explicit ScheduleRunner(Schedule schedule);

  // Appends everything due at or before `now` and not issued yet: commands (goal and formation
  // changes, and the kFault command of each starting fault) and fault transitions.
  void advance(double now, std::vector<protocol::Command>& commands,
               std::vector<FaultTransition>& transitions);
  // True while a command, a fault start or a finite fault end is still to come.
  bool pending() const;
  // The fault active on `agent` at `now` (per the windows, issued or not), or nullptr.
  const FaultWindow* activeFault(uint32_t agent, double now) const;
  // True once a crash fault of `agent` has started (crashes are permanent).
  bool crashed(uint32_t agent, double now) const;
  const Schedule& schedule() const { return schedule_; }

 private:
  Schedule schedule_;
  size_t next_command_ = 0;
  size_t next_start_ = 0;
  std::vector<bool> ended_;  // per fault: end issued
};

// The formation's goal centre and desired shape, as commands change them.
struct Goals {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // m, world frame
  Eigen::Matrix3Xd formation;                        // m, centroid frame, one column per agent

  Eigen::Vector3d goalOf(uint32_t agent) const { return center + formation.col(agent); }
  // kGoalChange replaces the centre; kFormationChange the shape (when it has one point per
  // agent); any other command changes nothing. Returns whether something changed.
  bool apply(const protocol::Command& command);
};

}  // namespace flip::sim_world
