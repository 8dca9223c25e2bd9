// One world tick without DDS (docs/runtime.md, World): due commands and faults, liveness, ground
// truth, FCL collision checks (collide only; penetration depth for agents that touch), collision
// events and the finish condition. The world process feeds it trajectories and publishes its
// output.
#pragma once

#include "flip/common/result.hpp"
#include "flip/planning/planner.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/sim_world/agent_tracks.hpp"
#include "flip/sim_world/collision_tracker.hpp"
#include "flip/sim_world/finish.hpp"
#include "flip/sim_world/lockstep.hpp"
#include "flip/sim_world/readiness.hpp"
#include "flip/sim_world/schedule.hpp"
#include "flip/world/collision.hpp"

#include <octomap/OcTree.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace flip::sim_world {

struct WorldSetup {
  std::vector<Eigen::Vector3d> starts;  // m: agent i's start, start_center + desired[:, i]
  Goals goals;                          // the initial goal centre and formation
  Schedule schedule;
  // Kills, restarts and late joins (the launcher acts on them; the world flags the agent
  // abnormal and down while it has no process, and waits for the late joiners' joins).
  std::vector<scenario::ProcessFaultSpec> process_faults;
  TrackParams tracks;
  FinishParams finish;
  double agent_radius_m = 0.15;  // m: collision sphere (agents.radius_m)
  double tick_hz = 50.0;         // ticks per sim second (world.clock.tick_hz)
  // m: obstacle penetration depths are searched up to this far (FCL distance cap); only agents
  // already colliding pay for it.
  double penetration_cap_m = 0.5;
  std::shared_ptr<const octomap::OcTree> tree;  // the map; null = no obstacles
};

// Everything WorldSim needs from the scenario and the map; errors name the field.
Result<WorldSetup> setupFromScenario(const scenario::Scenario& scenario,
                                     std::shared_ptr<const octomap::OcTree> tree);

struct TickOutput {
  protocol::GroundTruth ground_truth;       // sim_time, tick and every agent's state
  std::vector<protocol::Event> events;      // seq 0: the publisher numbers them
  std::vector<protocol::Command> commands;  // due goal, formation and fault commands
  FinishReason finish = FinishReason::kNotYet;
};

// What a restarted world takes up from the one before (world_checkpoint.hpp stores it).
struct WorldSnapshot {
  uint64_t tick = 0;  // the last tick run
  std::vector<AgentTrack> tracks;
  std::vector<OpenContact> open_contacts;
  CollisionCounts collision_counts;
};

struct WorldCounters {
  uint64_t ticks = 0;
  uint64_t skipped_positions = 0;  // non-finite agent positions left out of collision checks
  uint64_t events = 0;             // events produced
  uint64_t commands = 0;           // scheduled commands issued
};

class WorldSim {
 public:
  explicit WorldSim(WorldSetup setup);

  // A trajectory taken now (sim time of the last tick, 0 before the start) from `source` (the
  // publishing process's incarnation; AgentTracks::update).
  TrackUpdate onTrajectory(const protocol::AgentTrajectory& sample, uint32_t source = 0);
  // Before the start: agents appearing (kAgentUp) into `events`.
  void idle(std::vector<protocol::Event>& events);
  // Starts the clock: the next tick() is tick 0 at sim time 0.
  void start();
  // The state at the last tick, for a restarted world.
  WorldSnapshot snapshot() const;
  // A restarted world (instead of start()): the schedule and the process kills are issued up to
  // the snapshot's tick as the first world issued them, tick by tick, their commands appended to
  // `reissued` in that order (the commands' history, to send again); the tracks and the open
  // contacts are taken up, and the clock goes on at `next_tick` (> snapshot.tick: the sim time
  // the swarm flew on meanwhile). The ticks in between are not simulated: nobody checked them
  // for collisions.
  void resume(const WorldSnapshot& snapshot, uint64_t next_tick,
              std::vector<protocol::Command>& reissued);
  // After resume(): the agents that publish (up, not absent, crashed, silent or killed by now) but
  // have sent no trajectory stamped after `since` (the checkpoint's time). Until they have, their
  // bodies would fly plans the swarm replaced while no world looked.
  std::vector<uint32_t> staleTracks(double since) const;
  // After resume(): the clock goes on at `next_tick` instead (the time spent waiting for them).
  void skipTo(uint64_t next_tick);
  // Runs the next tick at sim time tick / tick_hz (call start() or resume() first).
  const TickOutput& tick();
  // The run is over: closes open collisions (end_time = the next tick's time) into `events`.
  void finish(std::vector<protocol::Event>& events);

  bool started() const { return started_; }
  double now() const { return now_; }             // sim time of the last tick (0 before)
  double step() const { return 1.0 / tick_hz_; }  // sim s per tick
  uint64_t nextTick() const { return next_tick_; }
  ReadyCheck ready(bool recorder_matched) const { return checkReady(tracks_, recorder_matched); }
  // The lockstep gate's view: up agents that are neither silent nor crashed are awaited.
  std::vector<GateAgent> gateAgents() const;

  const AgentTracks& tracks() const { return tracks_; }
  const CollisionTracker& collisions() const { return collisions_; }
  const Goals& goals() const { return goals_; }
  const WorldCounters& counters() const { return counters_; }
  // True while a command, a fault, a kill or an absence with an end (restart, late join) is to
  // come: the flight does not end early before them.
  bool schedulePending() const { return runner_.pending() || processFaultsPending(); }

 private:
  void applySchedule(std::vector<FaultTransition>& transitions);
  void checkCollisions();
  void applyProcessFaults();
  bool processFaultsPending() const;

  AgentTracks tracks_;
  ScheduleRunner runner_;
  Goals goals_;
  FinishCondition finish_;
  CollisionTracker collisions_;
  world::CollisionWorld world_;
  double radius_m_;
  double tick_hz_;
  double penetration_cap_m_;
  bool started_ = false;
  uint64_t next_tick_ = 0;
  double now_ = 0.0;
  TickOutput out_;
  WorldCounters counters_;
  // Reused per tick.
  std::vector<Eigen::Vector3d> positions_;
  std::vector<uint32_t> ids_;
  std::vector<Contact> contacts_;
  std::vector<FaultTransition> transitions_;
  std::vector<scenario::ProcessFaultSpec> process_faults_;  // sorted by at_s
  std::vector<bool> kill_applied_;                          // per process fault
};

}  // namespace flip::sim_world
