// One FLIP agent as a process: its DDS endpoints and the replanning loop on the world's sim clock
// (docs/runtime.md). The decisions live in pure parts: Mission (commands, faults),
// ReplanSchedule, PreStartBroadcast, the obstacle field and the planner. main.cpp constructs the
// node and calls run().
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "flip/agent/broadcast_repeats.hpp"
#include "flip/agent/mission.hpp"
#include "flip/agent/options.hpp"
#include "flip/agent/part_exit.hpp"
#include "flip/agent/prestart_broadcast.hpp"
#include "flip/agent/progress_monitor.hpp"
#include "flip/agent/replan_schedule.hpp"
#include "flip/agent/sim_clock_follower.hpp"
#include "flip/common/result.hpp"
#include "flip/planning/planner.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/transport/overrides.hpp"
#include "flip/transport/participant.hpp"
#include "flip/world/esdf.hpp"

namespace flip::agent {

// Plans and their outcome, for the log.
struct PlanCounters {
  std::uint64_t plans = 0;
  std::uint64_t failures = 0;           // no plan passed its check: the agent stopped
  std::uint64_t without_formation = 0;  // only the plan without the formation term passed
  std::uint64_t continuing = 0;         // no new plan passed; the committed one still did
  std::uint64_t late = 0;               // took longer than the planning lead (paced runs)
  std::uint64_t detours = 0;            // plans made as a stalled agent's detour
  std::uint64_t urgent = 0;             // publications repeated (BroadcastRepeats)
  std::uint64_t conflicts = 0;          // replans brought forward by a conflicting neighbour
};

class AgentNode {
 public:
  // Loads the scenario, builds the planner and the DDS participant (with `dds`, the FLIP_DDS_*
  // overrides main() read). Errors name the cause.
  static Result<std::unique_ptr<AgentNode>> create(const AgentOptions& options,
                                                   const transport::TransportOverrides& dds);
  ~AgentNode();

  // Runs until `stop` becomes true; returns the process exit code (0 = clean stop).
  int run(const std::atomic<bool>& stop);

 private:
  struct Endpoints;
  AgentNode(const AgentOptions& options, const scenario::Scenario& scenario,
            const planning::PlannerParams& params, Mission mission);

  void takeInputs();
  // A restart's first ground truth: the body's position becomes the committed hover.
  void takeBodyPosition();
  // False while an agent that came up during the flight still gathers the map and the others'
  // trajectories (one replanning period), so its first plan sees the swarm.
  bool joinedFlight() const;
  void onMap(const protocol::ObstacleMap& map);
  void waitForStart(double wall_now);
  void replan(double t);
  void flyFault(double t, double t_start, const Eigen::Matrix3d& state);
  void publish(double stamp, std::uint8_t status, const planning::PlanDiagnostics* diag);
  void repeatIfDue();
  void watchForConflict(const planning::Trajectory& other);
  void log(const std::string& line) const;
  bool recorderPresent() const;  // the recorder's participant is discovered (not lost)
  Eigen::Matrix3d stateAt(double t) const;

  AgentOptions options_;
  int agents_ = 0;
  planning::PlannerParams params_;
  std::unique_ptr<planning::Planner> planner_;
  Mission mission_;
  ReplanSchedule schedule_;
  PreStartBroadcast prestart_;
  ProgressMonitor progress_;
  BroadcastRepeats repeats_;
  SimClockFollower clock_;
  // Set when this agent flies on a host other than the run's first (network.hosts).
  std::optional<PartExit> part_exit_;

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<Endpoints> io_;
  std::unique_ptr<world::EsdfMap> esdf_;
  std::optional<std::pair<uint32_t, std::size_t>> map_digest_;  // version and bytes of esdf_'s map

  std::map<uint32_t, protocol::AgentTrajectory> others_;  // latest valid trajectory per agent
  double created_s_ = 0.0;  // steady clock at creation: start-up milestones are logged after it
  bool logged_all_heard_ = false;   // "holds every other agent's trajectory" logged once
  planning::Trajectory committed_;  // what this agent flies
  std::uint32_t seq_ = 0;
  std::optional<protocol::AgentTrajectory> last_sent_;  // what the others last heard from it
  double sim_time_ = 0.0;
  bool clock_running_ = false;
  // The newest command applied: a restarted world sends the history again with the same seqs.
  std::uint32_t last_command_seq_ = 0;
  bool lockstep_ = false;
  bool awaiting_body_ = false;    // --rejoin: no ground truth of its own body yet
  bool joins_in_flight_ = false;  // --rejoin, or the scenario's late joiner
  bool clock_seen_ = false;       // any clock tick taken
  // Sim time from which a mid-flight joiner may plan; -inf for an agent there from the start.
  double join_at_s_ = -1e300;
  PlanCounters counters_;
};

}  // namespace flip::agent
