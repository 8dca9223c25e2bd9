// Faults and timed commands of a scenario, issued once each as sim time advances.
#include "flip/sim_world/schedule.hpp"

#include "flip/scenario/formation.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace flip::sim_world {
namespace {

// A wander seed from the scenario seed, the agent and the fault's index (splitmix64-like).
uint64_t wanderSeed(uint64_t scenario_seed, uint32_t agent, size_t index) {
  uint64_t x =
      scenario_seed ^ (0x9E3779B97F4A7C15ull * (agent + 1)) ^ (0xBF58476D1CE4E5B9ull * index);
  x ^= x >> 31;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 29;
  return x;
}

}  // namespace

FaultWindow faultWindow(const scenario::FaultSpec& spec, uint64_t scenario_seed, size_t index) {
  FaultWindow w;
  w.agent = static_cast<uint32_t>(spec.agent);
  w.start_s = spec.at_s;
  const bool forever = !spec.until_s || spec.fault.kind == protocol::FaultKind::kCrash;
  w.end_s = forever ? kForever : *spec.until_s;
  w.fault = spec.fault;
  w.fault.duration_s = forever ? 0.0 : w.end_s - w.start_s;
  w.fault.wander_seed = spec.fault.kind == protocol::FaultKind::kWander
                            ? wanderSeed(scenario_seed, w.agent, index)
                            : 0;
  return w;
}

protocol::Command faultCommand(const FaultWindow& fault) {
  protocol::Command c;
  c.kind = protocol::CommandKind::kFault;
  c.sim_time = fault.start_s;
  c.target = fault.agent;
  c.fault = fault.fault;
  return c;
}

Result<Schedule> buildSchedule(const scenario::Scenario& scenario) {
  Schedule s;
  for (size_t i = 0; i < scenario.faults.size(); ++i) {
    s.faults.push_back(faultWindow(scenario.faults[i], scenario.seed, i));
  }
  std::stable_sort(
      s.faults.begin(), s.faults.end(),
      [](const FaultWindow& a, const FaultWindow& b) { return a.start_s < b.start_s; });
  for (size_t i = 0; i < scenario.commands.size(); ++i) {
    const scenario::CommandSpec& spec = scenario.commands[i];
    if (spec.goal_center) {
      protocol::Command c;
      c.kind = protocol::CommandKind::kGoalChange;
      c.sim_time = spec.at_s;
      c.goal = *spec.goal_center;
      s.commands.push_back(std::move(c));
    }
    if (spec.formation) {
      Result<Eigen::Matrix3Xd> shape =
          scenario::desiredFormation(*spec.formation, scenario.agents.count);
      if (!shape) {
        return Error{"commands[" + std::to_string(i) + "].formation: " + shape.error().message};
      }
      protocol::Command c;
      c.kind = protocol::CommandKind::kFormationChange;
      c.sim_time = spec.at_s;
      for (Eigen::Index k = 0; k < shape->cols(); ++k) {
        c.formation.emplace_back(shape->col(k));
      }
      s.commands.push_back(std::move(c));
    }
  }
  std::stable_sort(s.commands.begin(), s.commands.end(),
                   [](const protocol::Command& a, const protocol::Command& b) {
                     return a.sim_time < b.sim_time;
                   });
  return s;
}

ScheduleRunner::ScheduleRunner(Schedule schedule)
    : schedule_(std::move(schedule)), ended_(schedule_.faults.size(), false) {}

void ScheduleRunner::advance(double now, std::vector<protocol::Command>& commands,
                             std::vector<FaultTransition>& transitions) {
  // Ends first, so an agent's fault that ends at the instant another starts is over before it.
  for (size_t i = 0; i < next_start_; ++i) {
    const FaultWindow& f = schedule_.faults[i];
    if (!ended_[i] && f.end_s <= now) {
      ended_[i] = true;
      transitions.push_back({false, f});
    }
  }
  while (next_start_ < schedule_.faults.size() && schedule_.faults[next_start_].start_s <= now) {
    const FaultWindow& f = schedule_.faults[next_start_];
    commands.push_back(faultCommand(f));
    transitions.push_back({true, f});
    if (f.end_s <= now) {
      ended_[next_start_] = true;
      transitions.push_back({false, f});
    }
    ++next_start_;
  }
  while (next_command_ < schedule_.commands.size() &&
         schedule_.commands[next_command_].sim_time <= now) {
    commands.push_back(schedule_.commands[next_command_++]);
  }
}

bool ScheduleRunner::pending() const {
  if (next_command_ < schedule_.commands.size() || next_start_ < schedule_.faults.size()) {
    return true;
  }
  for (size_t i = 0; i < schedule_.faults.size(); ++i) {
    if (!ended_[i] && schedule_.faults[i].end_s != kForever) {
      return true;
    }
  }
  return false;
}

const FaultWindow* ScheduleRunner::activeFault(uint32_t agent, double now) const {
  for (const FaultWindow& f : schedule_.faults) {
    if (f.agent == agent && f.activeAt(now)) {
      return &f;
    }
  }
  return nullptr;
}

bool ScheduleRunner::crashed(uint32_t agent, double now) const {
  for (const FaultWindow& f : schedule_.faults) {
    if (f.agent == agent && f.kind() == protocol::FaultKind::kCrash && f.start_s <= now) {
      return true;
    }
  }
  return false;
}

bool Goals::apply(const protocol::Command& command) {
  if (command.kind == protocol::CommandKind::kGoalChange) {
    center = command.goal;
    return true;
  }
  if (command.kind == protocol::CommandKind::kFormationChange &&
      static_cast<Eigen::Index>(command.formation.size()) == formation.cols()) {
    for (size_t i = 0; i < command.formation.size(); ++i) {
      formation.col(static_cast<Eigen::Index>(i)) = command.formation[i];
    }
    return true;
  }
  return false;
}

}  // namespace flip::sim_world
