// Faults and timed commands of a scenario, issued once each as sim time advances.
#include "flip/sim_world/schedule.hpp"

#include "flip/planning/formations.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace flip::sim_world {
namespace {

// A wander seed that fits a double exactly (fault_params are doubles): 52 bits of a mix of the
// scenario seed, the agent and the fault's index.
double wanderSeed(uint64_t scenario_seed, uint32_t agent, size_t index) {
  uint64_t x =
      scenario_seed ^ (0x9E3779B97F4A7C15ull * (agent + 1)) ^ (0xBF58476D1CE4E5B9ull * index);
  x ^= x >> 31;
  return static_cast<double>(x & ((uint64_t{1} << 52) - 1));
}

FaultWindow windowOf(const scenario::FaultSpec& spec, uint64_t seed, size_t index) {
  FaultWindow w;
  w.agent = static_cast<uint32_t>(spec.agent);
  w.type = toFaultType(spec.type);
  w.start_s = spec.at_s;
  w.end_s = spec.until_s && spec.type != scenario::FaultType::kCrash ? *spec.until_s : kForever;
  if (spec.type == scenario::FaultType::kDrift) {
    w.params = {spec.drift_velocity_mps.x(), spec.drift_velocity_mps.y(),
                spec.drift_velocity_mps.z()};
  } else if (spec.type == scenario::FaultType::kWander) {
    w.params = {spec.wander_speed_mps, spec.wander_radius_m, wanderSeed(seed, w.agent, index)};
  }
  return w;
}

}  // namespace

Result<Eigen::Matrix3Xd> desiredFormation(const scenario::FormationSpec& spec, int agents) {
  const Result<planning::FormationShape> shape = planning::shapeFromName(toString(spec.shape));
  if (!shape) {
    return shape.error();
  }
  planning::FormationSpec made;
  made.shape = *shape;
  made.agents = agents;
  made.spacing_m = spec.spacing_m;
  made.seed = spec.seed;
  made.points.resize(3, static_cast<Eigen::Index>(spec.points.size()));
  for (size_t i = 0; i < spec.points.size(); ++i) {
    made.points.col(static_cast<Eigen::Index>(i)) = spec.points[i];
  }
  return planning::makeFormation(made);
}

transport::FaultType toFaultType(scenario::FaultType type) {
  switch (type) {
    case scenario::FaultType::kHover: return transport::FaultType::kHover;
    case scenario::FaultType::kDrift: return transport::FaultType::kDrift;
    case scenario::FaultType::kWander: return transport::FaultType::kWander;
    case scenario::FaultType::kIgnoreFormation: return transport::FaultType::kIgnoreFormation;
    case scenario::FaultType::kCrash: return transport::FaultType::kCrash;
    case scenario::FaultType::kSilent: return transport::FaultType::kSilent;
  }
  return transport::FaultType::kNone;
}

transport::Command faultCommand(const FaultWindow& fault) {
  transport::Command c;
  c.kind = transport::CommandKind::kFault;
  c.sim_time = fault.start_s;
  c.target = fault.agent;
  c.fault_type = fault.type;
  c.fault_duration = fault.end_s == kForever ? 0.0 : fault.end_s - fault.start_s;
  c.fault_params = fault.params;
  return c;
}

Result<Schedule> buildSchedule(const scenario::Scenario& scenario) {
  Schedule s;
  for (size_t i = 0; i < scenario.faults.size(); ++i) {
    s.faults.push_back(windowOf(scenario.faults[i], scenario.seed, i));
  }
  std::stable_sort(
      s.faults.begin(), s.faults.end(),
      [](const FaultWindow& a, const FaultWindow& b) { return a.start_s < b.start_s; });
  for (size_t i = 0; i < scenario.commands.size(); ++i) {
    const scenario::CommandSpec& spec = scenario.commands[i];
    if (spec.goal_center) {
      transport::Command c;
      c.kind = transport::CommandKind::kGoalChange;
      c.sim_time = spec.at_s;
      c.goal = *spec.goal_center;
      s.commands.push_back(std::move(c));
    }
    if (spec.formation) {
      Result<Eigen::Matrix3Xd> shape = desiredFormation(*spec.formation, scenario.agents.count);
      if (!shape) {
        return Error{"commands[" + std::to_string(i) + "].formation: " + shape.error().message};
      }
      transport::Command c;
      c.kind = transport::CommandKind::kFormationChange;
      c.sim_time = spec.at_s;
      for (Eigen::Index k = 0; k < shape->cols(); ++k) {
        c.formation.emplace_back(shape->col(k));
      }
      s.commands.push_back(std::move(c));
    }
  }
  std::stable_sort(s.commands.begin(), s.commands.end(),
                   [](const transport::Command& a, const transport::Command& b) {
                     return a.sim_time < b.sim_time;
                   });
  return s;
}

ScheduleRunner::ScheduleRunner(Schedule schedule)
    : schedule_(std::move(schedule)), ended_(schedule_.faults.size(), false) {}

void ScheduleRunner::advance(double now, std::vector<transport::Command>& commands,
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
    if (f.agent == agent && f.type == transport::FaultType::kCrash && f.start_s <= now) {
      return true;
    }
  }
  return false;
}

bool Goals::apply(const transport::Command& command) {
  if (command.kind == transport::CommandKind::kGoalChange) {
    center = command.goal;
    return true;
  }
  if (command.kind == transport::CommandKind::kFormationChange &&
      static_cast<Eigen::Index>(command.formation.size()) == formation.cols()) {
    for (size_t i = 0; i < command.formation.size(); ++i) {
      formation.col(static_cast<Eigen::Index>(i)) = command.formation[i];
    }
    return true;
  }
  return false;
}

}  // namespace flip::sim_world
