// The world's tick: schedule, liveness, ground truth, collisions, finish.
#include "flip/sim_world/world_sim.hpp"

#include "flip/scenario/formation.hpp"
#include "flip/scenario/planner_params.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace flip::sim_world {

Result<WorldSetup> setupFromScenario(const scenario::Scenario& scenario,
                                     std::shared_ptr<const octomap::OcTree> tree) {
  Result<Eigen::Matrix3Xd> formation =
      scenario::desiredFormation(scenario.agents.formation, scenario.agents.count);
  if (!formation) {
    return Error{"agents.formation: " + formation.error().message};
  }
  Result<Schedule> schedule = buildSchedule(scenario);
  if (!schedule) {
    return schedule.error();
  }
  Result<planning::PlannerParams> planner = scenario::plannerParamsFor(scenario);
  if (!planner) {
    return planner.error();
  }
  WorldSetup setup;
  for (Eigen::Index i = 0; i < formation->cols(); ++i) {
    setup.starts.emplace_back(scenario.agents.start_center + formation->col(i));
  }
  setup.goals.center = scenario.agents.goal_center;
  setup.goals.formation = *formation;
  setup.schedule = std::move(*schedule);
  setup.process_faults = scenario.process_faults;
  setup.tracks.tracking_noise_m = scenario.world.tracking_noise_m;
  setup.tracks.seed = scenario.seed;
  setup.tracks.rest_z_m = scenario.agents.radius_m;
  setup.finish.duration_s = scenario.duration_s;
  setup.agent_radius_m = scenario.agents.radius_m;
  setup.tick_hz = scenario.world.clock.tick_hz;
  setup.tree = std::move(tree);
  return setup;
}

WorldSim::WorldSim(WorldSetup setup)
    : tracks_(setup.starts, setup.tracks),
      runner_(std::move(setup.schedule)),
      goals_(std::move(setup.goals)),
      finish_(setup.finish),
      world_(setup.tree),
      radius_m_(setup.agent_radius_m),
      tick_hz_(setup.tick_hz),
      penetration_cap_m_(setup.penetration_cap_m),
      process_faults_(std::move(setup.process_faults)) {
  std::stable_sort(process_faults_.begin(), process_faults_.end(),
                   [](const auto& a, const auto& b) { return a.at_s < b.at_s; });
  kill_applied_.assign(process_faults_.size(), false);
  for (const scenario::ProcessFaultSpec& f : process_faults_) {
    if (f.kind == scenario::ProcessFaultKind::kLateJoin) {
      tracks_.markJoiningLate(static_cast<uint32_t>(f.agent));
    }
  }
  positions_.reserve(tracks_.size());
  ids_.reserve(tracks_.size());
}

TrackUpdate WorldSim::onTrajectory(const protocol::AgentTrajectory& sample, uint32_t source) {
  return tracks_.update(sample, now_, source);
}

void WorldSim::idle(std::vector<protocol::Event>& events) {
  const size_t before = events.size();
  tracks_.updateLiveness(now_, false, events);
  counters_.events += events.size() - before;
}

void WorldSim::start() {
  started_ = true;
  next_tick_ = 0;
}

WorldSnapshot WorldSim::snapshot() const {
  WorldSnapshot s;
  s.tick = next_tick_ == 0 ? 0 : next_tick_ - 1;
  s.tracks = tracks_.all();
  s.open_contacts = collisions_.openContacts();
  s.collision_counts = collisions_.counts();
  return s;
}

void WorldSim::resume(const WorldSnapshot& snapshot, uint64_t next_tick,
                      std::vector<protocol::Command>& reissued) {
  std::vector<FaultTransition> transitions;
  for (uint64_t k = 0; k <= snapshot.tick; ++k) {
    const size_t before = reissued.size();
    runner_.advance(static_cast<double>(k) / tick_hz_, reissued, transitions);
    for (size_t i = before; i < reissued.size(); ++i) goals_.apply(reissued[i]);
    transitions.clear();
  }
  const double last = static_cast<double>(snapshot.tick) / tick_hz_;
  for (size_t i = 0; i < process_faults_.size(); ++i) {
    const scenario::ProcessFaultSpec& f = process_faults_[i];
    kill_applied_[i] = f.kind == scenario::ProcessFaultKind::kKill && f.at_s <= last;
  }
  started_ = true;
  next_tick_ = std::max(next_tick, snapshot.tick + 1);
  now_ = static_cast<double>(next_tick_) / tick_hz_;
  tracks_.restore(snapshot.tracks, now_);
  collisions_.restore(snapshot.open_contacts, snapshot.collision_counts);
}

std::vector<uint32_t> WorldSim::staleTracks(double since) const {
  std::vector<uint32_t> stale;
  for (uint32_t id = 0; id < tracks_.size(); ++id) {
    const AgentTrack& t = tracks_.track(id);
    if (t.liveness != Liveness::kUp || t.absent || t.crashed || t.stamp > since) continue;
    const FaultWindow* fault = runner_.activeFault(id, now_);
    if (fault != nullptr && fault->kind() == protocol::FaultKind::kSilent) continue;
    bool killed = false;
    for (const scenario::ProcessFaultSpec& f : process_faults_) {
      // Killed and not (yet) started again: its process is gone, and nobody sends for it.
      killed = killed ||
               (f.agent == static_cast<int>(id) && f.kind == scenario::ProcessFaultKind::kKill &&
                f.at_s <= now_ && (!f.until_s || *f.until_s > now_));
    }
    if (!killed) stale.push_back(id);
  }
  return stale;
}

void WorldSim::skipTo(uint64_t next_tick) {
  next_tick_ = std::max(next_tick_, next_tick);
  now_ = static_cast<double>(next_tick_) / tick_hz_;
}

void WorldSim::applySchedule(std::vector<FaultTransition>& transitions) {
  const size_t before = out_.commands.size();
  runner_.advance(now_, out_.commands, transitions);
  for (size_t i = before; i < out_.commands.size(); ++i) {
    goals_.apply(out_.commands[i]);
  }
  counters_.commands += out_.commands.size() - before;
  for (const FaultTransition& f : transitions) {
    if (f.start && f.fault.kind() == protocol::FaultKind::kCrash) {
      tracks_.crash(f.fault.agent, now_);
    }
  }
}

void WorldSim::applyProcessFaults() {
  for (size_t i = 0; i < process_faults_.size(); ++i) {
    const scenario::ProcessFaultSpec& f = process_faults_[i];
    if (f.kind != scenario::ProcessFaultKind::kKill || kill_applied_[i] || f.at_s > now_) continue;
    kill_applied_[i] = true;
    const auto agent = static_cast<uint32_t>(f.agent);
    tracks_.markKilled(agent);
    if (f.body == scenario::KilledBody::kHover) tracks_.hoverAt(agent, now_);
    if (f.body == scenario::KilledBody::kFall) tracks_.fallFrom(agent, now_);
  }
}

bool WorldSim::processFaultsPending() const {
  for (size_t i = 0; i < process_faults_.size(); ++i) {
    const scenario::ProcessFaultSpec& f = process_faults_[i];
    const bool kill = f.kind == scenario::ProcessFaultKind::kKill;
    if (kill && !kill_applied_[i]) return true;
    const bool comes_back = !kill || f.until_s.has_value();
    if (comes_back && tracks_.track(static_cast<uint32_t>(f.agent)).absent) return true;
  }
  return false;
}

void WorldSim::checkCollisions() {
  std::vector<protocol::AgentState>& agents = out_.ground_truth.agents;
  positions_.clear();
  ids_.clear();
  for (const protocol::AgentState& a : agents) {
    if (tracks_.inAirspace(a.id)) {
      positions_.push_back(a.position);
      ids_.push_back(a.id);
    }
  }
  world::SwarmCheckParams params;
  params.agent_radius_m = radius_m_;
  params.compute_clearance = false;
  const world::SwarmCheck check = world_.checkSwarm(positions_, params);
  counters_.skipped_positions += static_cast<uint64_t>(check.skipped_agents);
  contacts_.clear();
  for (int k : check.obstacle_collisions) {
    // A dead body falling through the trees is not the swarm's collision; into an agent it is.
    if (tracks_.falling(ids_[static_cast<size_t>(k)])) continue;
    const Eigen::Vector3d& p = positions_[static_cast<size_t>(k)];
    const world::SphereClearance c = world_.sphereClearance(p, radius_m_, penetration_cap_m_);
    const double depth = std::isfinite(c.clearance_m) ? std::max(0.0, -c.clearance_m) : 0.0;
    contacts_.push_back({protocol::EventKind::kCollisionObstacle, ids_[static_cast<size_t>(k)],
                         protocol::kNoAgent, p, depth});
  }
  for (const world::AgentPair& pair : check.colliding_pairs) {
    const size_t a = static_cast<size_t>(pair.first);
    const size_t b = static_cast<size_t>(pair.second);
    contacts_.push_back({protocol::EventKind::kCollisionAgent, std::min(ids_[a], ids_[b]),
                         std::max(ids_[a], ids_[b]), 0.5 * (positions_[a] + positions_[b]),
                         std::max(0.0, -pair.distance_m)});
  }
  collisions_.update(now_, contacts_, out_.events);
  for (protocol::AgentState& a : agents) {
    if (collisions_.colliding(a.id)) {
      a.flags |= protocol::kAgentColliding;
    }
  }
}

const TickOutput& WorldSim::tick() {
  now_ = static_cast<double>(next_tick_) / tick_hz_;
  out_.events.clear();
  out_.commands.clear();
  transitions_.clear();
  applySchedule(transitions_);
  applyProcessFaults();
  tracks_.updateLiveness(now_, true, out_.events);
  tracks_.sample(now_, out_.ground_truth.agents);
  out_.ground_truth.sim_time = now_;
  out_.ground_truth.tick = next_tick_;
  for (protocol::AgentState& a : out_.ground_truth.agents) {
    const AgentTrack& t = tracks_.track(a.id);
    if (runner_.activeFault(a.id, now_) != nullptr || t.crashed || t.absent) {
      a.flags |= protocol::kAgentAbnormal;
    }
  }
  for (const FaultTransition& f : transitions_) {
    protocol::Event e;
    e.kind = f.start ? protocol::EventKind::kFaultStart : protocol::EventKind::kFaultEnd;
    e.sim_time = now_;
    e.end_time = now_;
    e.agent_id = f.fault.agent;
    e.fault = f.fault.kind();
    e.position = out_.ground_truth.agents[f.fault.agent].position;
    e.value = f.fault.end_s == kForever ? 0.0 : f.fault.end_s - f.fault.start_s;
    e.detail = protocol::toString(f.fault.kind());
    out_.events.push_back(std::move(e));
  }
  checkCollisions();
  out_.finish = finish_.update(now_, out_.ground_truth.agents, goals_, runner_.pending());
  counters_.events += out_.events.size();
  ++counters_.ticks;
  ++next_tick_;
  return out_;
}

void WorldSim::finish(std::vector<protocol::Event>& events) {
  const size_t before = events.size();
  collisions_.closeAll(static_cast<double>(next_tick_) / tick_hz_, events);
  counters_.events += events.size() - before;
}

std::vector<GateAgent> WorldSim::gateAgents() const {
  std::vector<GateAgent> agents(tracks_.size());
  for (uint32_t id = 0; id < tracks_.size(); ++id) {
    const AgentTrack& t = tracks_.track(id);
    const FaultWindow* fault = runner_.activeFault(id, now_);
    const bool silent = fault != nullptr && fault->kind() == protocol::FaultKind::kSilent;
    agents[id].awaited = t.liveness == Liveness::kUp && !t.crashed && !silent;
    agents[id].stamp = t.stamp;
  }
  return agents;
}

}  // namespace flip::sim_world
