// The runtime's messages as plain C++ (no DDS): what agents, world and recorder publish and take.
// SI units, world frame (metres, z up), times in simulation-clock seconds unless a name says
// otherwise. The wire form is idl/flip_msgs/*.idl; only core/transport converts between the two.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flip/planning/trajectory.hpp"

namespace flip::protocol {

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

// rt/flip/clock: the simulation clock, one sample every world.clock.broadcast_hz (per tick in
// lockstep).
struct ClockTick {
  double sim_time = 0.0;      // s
  uint64_t tick = 0;          // +1 per clock sample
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
  kFaultStart = 3,         // `fault` became active on agent_id
  kFaultEnd = 4,           // `fault` ended on agent_id
  kAgentUp = 5,            // agent_id's process appeared
  kAgentDown = 6,          // agent_id's process disappeared (exit, crash or lease expiry)
};
const char* toString(EventKind kind);

// The abnormal behaviours the world can assign to an agent (docs/runtime.md, "Faults"). A normal
// agent never learns who else is abnormal: the others' RANSAC and swarm terms must cope.
enum class FaultKind : uint8_t {
  kNone = 0,
  kHover = 1,            // stops planning and holds its position, still broadcasting
  kDrift = 2,            // flies a constant velocity (Fault::drift_velocity_mps)
  kWander = 3,           // flies rest-to-rest hops to random points of a disc (Fault::wander_*)
  kIgnoreFormation = 4,  // plans to its goal without the formation cost
  kSilent = 5,           // keeps flying its last trajectory and stops publishing
  kCrash = 6,            // stops planning and publishing for good; the world holds it in place
};
inline constexpr uint8_t kMaxFaultKind = 6;  // largest valid FaultKind value
const char* toString(FaultKind kind);
// "hover", "drift", "wander", "ignore_formation", "silent", "crash" (and "none").
std::optional<FaultKind> faultKindFromString(std::string_view name);

// One fault as the world assigns it (Command::fault) and as scenario files describe it. Only the
// fields of its kind are used.
struct Fault {
  FaultKind kind = FaultKind::kNone;
  // s of sim time from the command's sim_time to the fault's end; 0 = to the end of the run.
  double duration_s = 0.0;
  Eigen::Vector3d drift_velocity_mps = Eigen::Vector3d::Zero();  // kDrift, world frame
  double wander_speed_mps = 1.0;                                 // kWander: speed of each hop
  double wander_radius_m = 3.0;  // kWander: the disc around where the fault began
  uint64_t wander_seed = 0;      // kWander: the stream of hop targets (the world derives it)
  bool operator==(const Fault&) const = default;
};

// rt/flip/events.
struct Event {
  uint32_t seq = 0;  // strictly increasing per publisher
  EventKind kind = EventKind::kCollisionObstacle;
  double sim_time = 0.0;  // s, when it happened
  double end_time = 0.0;  // s, when it ended (= sim_time if unknown)
  uint32_t agent_id = 0;
  uint32_t other_id = kNoAgent;                        // kCollisionAgent only
  FaultKind fault = FaultKind::kNone;                  // kFaultStart / kFaultEnd only
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  double value = 0.0;
  int64_t wall_stamp_ns = 0;  // set by Writer::publish
  std::string detail;         // at most ValidationParams::max_text chars
};

enum class CommandKind : uint8_t {
  kStart = 1,            // start flying at sim_time
  kGoalChange = 2,       // new goal of the formation centroid (goal)
  kFormationChange = 3,  // new desired formation (formation, one point per agent)
  kFault = 4,            // make target abnormal: fault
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
  std::vector<Eigen::Vector3d> formation;  // m, centroid frame, by agent id (kFormationChange)
  Fault fault;                             // kFault
  int64_t wall_stamp_ns = 0;               // set by Writer::publish
};

}  // namespace flip::protocol
