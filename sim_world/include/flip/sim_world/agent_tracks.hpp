// Ground truth of every agent (docs/runtime.md, World): its committed trajectory sampled at sim
// time with the shared prediction rule, optional seeded tracking noise, liveness (up and down
// events) and what each agent last reported (status, neighbours, stamp) for readiness and lockstep.
#pragma once

#include "flip/planning/prediction.hpp"
#include "flip/planning/trajectory.hpp"
#include "flip/protocol/messages.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace flip::sim_world {

struct TrackParams {
  // Std dev of Gaussian noise added to each position coordinate at every tick (m); 0 = perfect
  // tracking. The scenario's world.tracking_noise_m.
  double tracking_noise_m = 0.0;
  // Seed of the noise stream (the scenario seed): the same trajectories give the same noise.
  uint64_t seed = 1;
  // Sim seconds after the start without a new trajectory before an agent counts as down. Agents
  // publish every replanning period (1 s); 6 s tolerates five lost broadcasts in a row, which
  // 20 % loss produces now and then in a 20-agent flight (3 s flagged healthy agents down).
  double down_after_s = 6.0;
  // A killed body that falls (scenario::KilledBody::kFall) drops straight down at this
  // acceleration to rest_z_m (the ground at z = 0 plus the agent's radius).
  double gravity_mps2 = 9.81;
  double rest_z_m = 0.15;
};

enum class TrackUpdate {
  kAccepted,        // stored; sampled from its start time on
  kUnknownAgent,    // agent_id is not below the agent count
  kInvalid,         // the trajectory fails Trajectory::check() (empty, non-finite, bad sizes)
  kStale,           // seq not newer than the agent's last accepted one
  kIgnoredCrashed,  // the agent has crashed: its trajectories no longer move it
};
const char* toString(TrackUpdate update);

enum class Liveness {
  kUnknown,  // not heard yet (and not yet overdue)
  kUp,       // trajectories arrive
  kDown,     // crashed, or nothing for down_after_s of sim time after the start
};
const char* toString(Liveness liveness);

// What the world holds about one agent.
struct AgentTrack {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // m: where it stands before any trajectory
  // The newest trajectory that has started, and one received ahead of its start time (a replan
  // at t starts at t + lead; until then the agent still flies the committed one).
  planning::Trajectory current;
  planning::Trajectory pending;
  bool heard = false;         // any trajectory accepted
  uint32_t seq = 0;           // newest accepted seq
  uint32_t source = 0;        // the publisher of the newest accepted one (its incarnation)
  double stamp = -1.0;        // s: AgentTrajectory::stamp of the newest accepted one
  uint8_t status = 0;         // PlannerStats::status of the newest (protocol::AgentStatus codes)
  uint32_t neighbours = 0;    // PlannerStats::neighbours of the newest
  double last_heard_s = 0.0;  // sim time of the newest arrival
  Liveness liveness = Liveness::kUnknown;
  bool crashed = false;
  // No process speaks for the agent (a scheduled kill, or before a late join): liveness is down
  // until a trajectory from a new process (source) arrives. The killed process's last
  // trajectories still move the body: it flies what the others hold of it.
  bool absent = false;
  bool joins_late = false;  // not started yet: its body waits off the airspace at `start`
  std::optional<uint32_t> dead_source;             // the killed process, while absent after a kill
  Eigen::Vector3d hold = Eigen::Vector3d::Zero();  // m: crash, hover or fall-start position
  bool hovering = false;      // killed with body hover: held at `hold` until a new process speaks
  bool falling = false;       // killed with body fall: dropping from `hold` since fall_start_s
  double fall_start_s = 0.0;  // s
  bool landed = false;        // a fall that reached the ground: off the airspace
};

// Counters of what the tracks dropped.
struct TrackCounters {
  uint64_t accepted = 0;
  uint64_t unknown_agent = 0;
  uint64_t invalid = 0;
  uint64_t stale = 0;
  uint64_t ignored_crashed = 0;
  uint64_t rejoined = 0;  // trajectories that ended an absence (restart or late join)
  uint64_t dropped() const { return unknown_agent + invalid + stale + ignored_crashed; }
};

class AgentTracks {
 public:
  // One track per start position (agent ids 0..N-1).
  AgentTracks(std::vector<Eigen::Vector3d> starts, const TrackParams& params);

  // A trajectory taken at sim time `now` from the process `source` (its incarnation, or any
  // constant for a single source). Sequence numbers are compared within one source: a new source
  // for an agent (a restarted process, which the transport admits only after the previous one
  // fell silent: protocol::SourceArbiter) starts afresh instead of being refused as stale.
  TrackUpdate update(const protocol::AgentTrajectory& sample, double now, uint32_t source = 0);
  // A scheduled kill of the agent's process at `now`: down at once (a kAgentDown event "killed"),
  // up again with the first trajectory of another process (a restart).
  void markKilled(uint32_t agent);
  // The agent's process starts later (a late join): down, and outside the collision checks
  // (inAirspace) until its first trajectory.
  void markJoiningLate(uint32_t agent);
  // False for a late joiner not heard yet: its body is not flying.
  bool inAirspace(uint32_t agent) const {
    return !tracks_[agent].joins_late && !tracks_[agent].crashed && !tracks_[agent].landed;
  }
  // The agent stops where it is at `now` (position held, velocity zero) and stays down.
  void crash(uint32_t agent, double now);
  // A killed agent's body (after markKilled) hovers where it is at `now` until a new process
  // speaks for it, or falls from there to the ground and stays.
  void hoverAt(uint32_t agent, double now);
  void fallFrom(uint32_t agent, double now);
  bool falling(uint32_t agent) const { return tracks_[agent].falling; }
  // Up and down transitions at `now`: kAgentUp when an agent is first heard (or heard again after
  // being down); kAgentDown when it has crashed or, once `started`, nothing came for
  // down_after_s (also if it was never heard). Appends events (seq 0; the publisher numbers
  // them).
  void updateLiveness(double now, bool started, std::vector<protocol::Event>& events);
  // Positions (noise included), velocities and the kAgentDown flag of every agent at `now`, into
  // `out` (resized to N; ids set; the other flags cleared).
  void sample(double now, std::vector<protocol::AgentState>& out);

  // Every track, and the same back at `now` (a restarted world): an agent that was up stays up
  // for down_after_s from `now`, as its next trajectory may be a replanning period away.
  const std::vector<AgentTrack>& all() const { return tracks_; }
  void restore(std::vector<AgentTrack> tracks, double now);

  size_t size() const { return tracks_.size(); }
  const AgentTrack& track(uint32_t agent) const { return tracks_[agent]; }
  const TrackCounters& counters() const { return counters_; }
  uint32_t upCount() const;

 private:
  Eigen::Vector3d positionAt(AgentTrack& t, double now, Eigen::Vector3d* velocity) const;

  std::vector<AgentTrack> tracks_;
  TrackParams params_;
  TrackCounters counters_;
  std::mt19937_64 rng_;
};

// Standard normal from two portable uniform draws (Box-Muller), so noise is the same everywhere.
double standardNormal(std::mt19937_64& rng);

}  // namespace flip::sim_world
