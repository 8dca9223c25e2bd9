// flip_world's DDS side: the participant and endpoints of the world, the start-up wait, the paced
// (or lockstep) tick loop publishing clock, ground truth, events and commands, and the end.
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/sim_world/clock_governor.hpp"
#include "flip/sim_world/lockstep.hpp"
#include "flip/sim_world/options.hpp"
#include "flip/sim_world/pacing.hpp"
#include "flip/sim_world/world_map.hpp"
#include "flip/sim_world/world_sim.hpp"
#include "flip/transport/overrides.hpp"
#include "flip/transport/participant.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flip::sim_world {

class WorldNode {
 public:
  // Loads nothing itself: the scenario is loaded, the map built. `signal_fd` is a signalfd of
  // SIGINT/SIGTERM/SIGHUP (blocked by the caller), polled wherever the loop waits. `dds` are the
  // FLIP_DDS_* overrides main() read.
  static Result<std::unique_ptr<WorldNode>> create(const WorldOptions& options,
                                                   const scenario::Scenario& scenario, WorldMap map,
                                                   int signal_fd,
                                                   const transport::TransportOverrides& dds);
  ~WorldNode();

  // Start-up, flight and end; returns the exit status (0: the flight ended or a signal stopped
  // it; 1: a publish of the map or a file write failed).
  int run();

 private:
  WorldNode() = default;
  bool waitUntil(double wall_deadline);  // false when a signal arrived
  double wall() const;
  void takeTrajectories();
  void publishEvents(std::vector<protocol::Event>& events);
  void publishCommand(protocol::Command command);
  void publishClock(bool running);
  double clockRate() const;  // the governed rate, or the asked one
  void governClock();        // world.clock.adaptive: the rate the agents' plans keep up with
  bool discover();           // false: interrupted
  bool fly(bool resumed);    // false: interrupted
  // A restarted world: the checkpoint taken up, the commands' history sent again; false (logged)
  // when the checkpoint is missing or damaged.
  bool resumeFromCheckpoint();
  // world_state.json every kCheckpointPeriodS, in runs that schedule a world restart.
  void checkpointIfDue();
  void holdLockstep();
  void logStatus(bool flying);
  void logEvent(const protocol::Event& e);
  bool writeReady(double discovery_s);
  void finishRun(const char* reason);

  WorldOptions options_;
  scenario::Scenario scenario_;
  WorldMap map_;
  int signal_fd_ = -1;
  int signal_ = 0;
  std::unique_ptr<WorldSim> sim_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Writer<protocol::ClockTick>> clock_;
  std::unique_ptr<transport::Writer<protocol::GroundTruth>> ground_truth_;
  std::unique_ptr<transport::Writer<protocol::ObstacleMap>> map_writer_;
  std::unique_ptr<transport::Writer<protocol::Event>> events_;
  std::unique_ptr<transport::Writer<protocol::Command>> commands_;
  std::unique_ptr<transport::Reader<protocol::AgentTrajectory>> trajectories_;
  std::unique_ptr<LockstepGate> gate_;
  std::unique_ptr<TickPacer> pacer_;
  std::unique_ptr<ClockGovernor> governor_;  // null unless world.clock.adaptive (not lockstep)
  RateMeter rate_;
  LineBudget event_lines_{5.0, 20.0};
  std::vector<protocol::AgentTrajectory> taken_;
  std::vector<protocol::ReceiveInfo> taken_from_;
  std::vector<protocol::Event> pending_events_;
  uint32_t event_seq_ = 0;
  uint32_t command_seq_ = 0;
  uint64_t clock_tick_ = 0;    // clock samples sent
  uint64_t flight_ticks_ = 0;  // ticks since this process started the flight
  uint64_t publish_failures_ = 0;
  double wall0_ = 0.0;
  double start_wall_ = 0.0;
  double next_status_ = 0.0;
  double tick_cpu_s_ = 0.0;    // thread CPU in WorldSim::tick() since the last status line
  uint64_t tick_count_ = 0;    // ticks since the last status line
  double process_cpu0_ = 0.0;  // process CPU s at the last status line
  double status_wall_ = 0.0;   // wall s of the last status line
  bool checkpoints_ = false;   // the scenario restarts the world: write world_state.json
  double last_checkpoint_wall_ = -1e300;
};

}  // namespace flip::sim_world
