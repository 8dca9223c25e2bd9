// The runtime's messages as plain C++ (no DDS): what agents, world and recorder publish and take.
// SI units, world frame (metres, z up), times in simulation-clock seconds unless a name says
// otherwise. The wire form is idl/flip_msgs/*.idl; only core/transport converts between the two.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "flip/planning/trajectory.hpp"

namespace flip::transport {

// "No agent" in Event::other_id and "every agent" in Command::target.
inline constexpr uint32_t kNoAgent = 0xFFFFFFFFu;

// Cumulative network counters of one process (emulated network plus sample validation).
struct NetworkStats {
  uint64_t datagrams_received = 0;  // datagrams that reached the transport, all senders
  uint64_t datagrams_dropped = 0;   // of those, dropped by the emulated network
  uint64_t datagrams_delayed = 0;   // of those, delivered later by the emulated latency
  double delay_mean_ms = 0.0;       // ms, mean emulated delay over the delayed datagrams
  uint64_t samples_accepted = 0;    // DDS samples that passed validation, all topics
  uint64_t samples_rejected = 0;    // DDS samples dropped by validation, all topics
};

// Statistics of the replan that produced a trajectory (filled by the agent).
struct PlannerStats {
  uint8_t status = 0;         // the planner's status code, 0 = success
  uint32_t iterations = 0;    // optimiser iterations
  double plan_time_ms = 0.0;  // ms of wall time for the whole replan
  double ofps_time_ms = 0.0;  // ms of wall time in OFPS registration
  uint32_t inliers = 0;       // neighbour trajectories accepted as inliers
  uint32_t neighbours = 0;    // neighbour trajectories considered
};

// rt/flip/trajectory: one agent's committed trajectory, one DDS instance per agent.
struct AgentTrajectory {
  uint32_t agent_id = 0;            // the sender's own id (checked against its DDS identity)
  uint32_t seq = 0;                 // strictly increasing per agent
  double stamp = 0.0;               // s, sim clock when the replan began
  int64_t wall_stamp_ns = 0;        // set by Writer::publish (CLOCK_REALTIME ns)
  planning::Trajectory trajectory;  // absolute start time on the sim clock, ascending coefficients
  PlannerStats planner;
  NetworkStats network;  // set by Writer::publish from the sending participant
};

// rt/flip/clock: the simulation clock, one sample per tick.
struct ClockTick {
  double sim_time = 0.0;      // s
  uint64_t tick = 0;          // +1 per tick
  double step = 0.0;          // s of sim time per tick
  double rate = 1.0;          // target real-time factor (sim s per wall s)
  bool running = false;       // false before start and after stop or pause
  bool lockstep = false;      // the world waits for every agent before each tick
  int64_t wall_stamp_ns = 0;  // set by Writer::publish
};

// Bits of AgentState::flags.
enum AgentFlag : uint8_t {
  kAgentAbnormal = 1,   // a fault is active on this agent
  kAgentDown = 2,       // its process is gone
  kAgentColliding = 4,  // in collision at this tick
};

struct AgentState {
  uint32_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s
  uint8_t flags = 0;                                   // AgentFlag bits; 0 = normal
  bool abnormal() const { return (flags & kAgentAbnormal) != 0; }
};

// rt/flip/ground_truth: every agent's state at one tick.
struct GroundTruth {
  double sim_time = 0.0;
  uint64_t tick = 0;
  int64_t wall_stamp_ns = 0;  // set by Writer::publish
  std::vector<AgentState> agents;
};

// rt/flip/map: the obstacle map as OctoMap binary (.bt bytes); kept for late joiners.
struct ObstacleMap {
  uint32_t version = 1;                                  // +1 per replacement
  uint64_t seed = 0;                                     // generator seed, 0 if loaded
  double resolution = 0.1;                               // m, leaf size
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();  // m
  std::string source;                                    // "generated:<kind>" or a file name
  int64_t wall_stamp_ns = 0;                             // set by Writer::publish
  std::vector<uint8_t> octomap_binary;                   // octomap::OcTree::writeBinary output
};

enum class EventKind : uint8_t {
  kCollisionObstacle = 1,  // agent_id touched an obstacle; value = penetration depth (m)
  kCollisionAgent = 2,     // agent_id and other_id touched; value = penetration depth (m)
  kFaultStart = 3,         // fault_type became active on agent_id
  kFaultEnd = 4,           // fault_type ended on agent_id
  kAgentUp = 5,            // agent_id's process appeared
  kAgentDown = 6,          // agent_id's process disappeared (exit, crash or lease expiry)
};
const char* toString(EventKind kind);

enum class FaultType : uint8_t {
  kNone = 0,
  kHover = 1,            // stays where it is
  kDrift = 2,            // moves at a constant velocity (fault_params: vx, vy, vz in m/s)
  kWander = 3,           // random walk (fault_params: speed m/s, radius m, seed)
  kIgnoreFormation = 4,  // flies to its goal ignoring the formation cost
  kWrongTrajectory = 5,  // broadcasts a trajectory it does not fly
  kSilent = 6,           // keeps flying its last trajectory but stops publishing
  kCrash = 7,            // stops publishing and exits; the world holds it where it was
};
inline constexpr uint8_t kMaxFaultType = 7;  // largest valid FaultType value
const char* toString(FaultType type);

// rt/flip/events.
struct Event {
  uint32_t seq = 0;  // strictly increasing per publisher
  EventKind kind = EventKind::kCollisionObstacle;
  double sim_time = 0.0;  // s, when it happened
  double end_time = 0.0;  // s, when it ended (= sim_time if unknown)
  uint32_t agent_id = 0;
  uint32_t other_id = kNoAgent;                        // kCollisionAgent only
  FaultType fault_type = FaultType::kNone;             // kFaultStart / kFaultEnd only
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  double value = 0.0;
  int64_t wall_stamp_ns = 0;  // set by Writer::publish
  std::string detail;         // at most ValidationParams::max_text chars
};

enum class CommandKind : uint8_t {
  kStart = 1,            // start flying at sim_time
  kGoalChange = 2,       // new goal of the formation centroid (goal)
  kFormationChange = 3,  // new desired formation (formation, one point per agent)
  kFault = 4,            // make target abnormal: fault_type, fault_duration, fault_params
  kStop = 5,             // stop and hold position
};
const char* toString(CommandKind kind);

// rt/flip/commands.
struct Command {
  uint32_t seq = 0;  // strictly increasing per publisher
  CommandKind kind = CommandKind::kStart;
  double sim_time = 0.0;                           // s, when it takes effect
  uint32_t target = kNoAgent;                      // an agent id, or kNoAgent = every agent
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // m, world frame (kGoalChange)
  std::vector<Eigen::Vector3d> formation;   // m, centroid frame, by agent id (kFormationChange)
  FaultType fault_type = FaultType::kNone;  // kFault
  double fault_duration = 0.0;              // s, 0 = until the run ends (kFault)
  std::vector<double> fault_params;         // see FaultType; at most max_fault_params
  int64_t wall_stamp_ns = 0;                // set by Writer::publish
};

}  // namespace flip::transport
