// The run's events for the time axis (pure): events.jsonl lines (the world's events, the commands
// it sent, the recorder's own records) into what a reader wants marked: collisions (each contact
// once, at its start), faults, agents going down and coming back, goal and formation changes.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace flip::report {

struct RunEvent {
  double t = 0.0;           // sim s
  std::string kind;         // events.jsonl's kind: collision_agent, fault_start, goal_change, ...
  std::string event_class;  // collision, fault, down, command
  std::vector<int> agents;  // the agents it concerns (none for a swarm-wide command)
  std::string label;        // "agents 3 and 5 collide"
  std::optional<Eigen::Vector3d> position;  // where, when the event says
};

struct RunEvents {
  std::vector<RunEvent> events;  // in file order
  int bad_lines = 0;             // lines that are not a JSON object (a half-written last line)
};

// Keeps: collision starts (counted_start), fault_start / fault_end, agent_down, agent_up of an
// agent that was down before (the first "up" of every agent is the start-up), and the
// goal_change / formation_change commands. Leaves out start, stop, the fault commands (the world's
// fault_start says the same) and the map and recorder records.
RunEvents parseEventLines(const std::vector<std::string>& lines);

}  // namespace flip::report
