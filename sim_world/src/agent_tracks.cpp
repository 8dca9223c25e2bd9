// Per-agent ground truth: committed trajectory sampling, noise, liveness and reported state.
#include "flip/sim_world/agent_tracks.hpp"

#include "flip/world/forest.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace flip::sim_world {

const char* toString(TrackUpdate update) {
  switch (update) {
    case TrackUpdate::kAccepted:
      return "accepted";
    case TrackUpdate::kUnknownAgent:
      return "unknown_agent";
    case TrackUpdate::kInvalid:
      return "invalid";
    case TrackUpdate::kStale:
      return "stale";
    case TrackUpdate::kIgnoredCrashed:
      return "ignored_crashed";
  }
  return "unknown";
}

const char* toString(Liveness liveness) {
  switch (liveness) {
    case Liveness::kUnknown:
      return "unknown";
    case Liveness::kUp:
      return "up";
    case Liveness::kDown:
      return "down";
  }
  return "invalid";
}

double standardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - world::uniform01(rng());  // (0, 1]: log stays finite
  const double u2 = world::uniform01(rng());
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

AgentTracks::AgentTracks(std::vector<Eigen::Vector3d> starts, const TrackParams& params)
    : params_(params), rng_(params.seed) {
  tracks_.resize(starts.size());
  for (size_t i = 0; i < starts.size(); ++i) {
    tracks_[i].start = starts[i];
    tracks_[i].hold = starts[i];
  }
}

TrackUpdate AgentTracks::update(const protocol::AgentTrajectory& sample, double now,
                                uint32_t source) {
  if (sample.agent_id >= tracks_.size()) {
    ++counters_.unknown_agent;
    return TrackUpdate::kUnknownAgent;
  }
  AgentTrack& t = tracks_[sample.agent_id];
  if (t.crashed) {
    ++counters_.ignored_crashed;
    return TrackUpdate::kIgnoredCrashed;
  }
  if (sample.trajectory.check() != planning::TrajectoryCheck::kOk) {
    ++counters_.invalid;
    return TrackUpdate::kInvalid;
  }
  if (t.heard && source == t.source && sample.seq <= t.seq) {
    ++counters_.stale;
    return TrackUpdate::kStale;
  }
  if (sample.trajectory.startTime() <= now || t.current.empty()) {
    t.current = sample.trajectory;
    t.pending = planning::Trajectory();
  } else {
    t.pending = sample.trajectory;
  }
  if (t.absent && (!t.dead_source || source != *t.dead_source)) {
    t.absent = false;
    t.hovering = false;
    t.joins_late = false;
    t.dead_source.reset();
    ++counters_.rejoined;
  }
  t.heard = true;
  t.seq = sample.seq;
  t.source = source;
  t.stamp = sample.stamp;
  t.status = sample.planner.status;
  t.neighbours = sample.planner.neighbours;
  t.last_heard_s = now;
  ++counters_.accepted;
  return TrackUpdate::kAccepted;
}

void AgentTracks::markKilled(uint32_t agent) {
  if (agent >= tracks_.size() || tracks_[agent].crashed) return;
  AgentTrack& t = tracks_[agent];
  t.absent = true;
  t.dead_source = t.heard ? std::optional<uint32_t>(t.source) : std::nullopt;
}

void AgentTracks::markJoiningLate(uint32_t agent) {
  if (agent >= tracks_.size() || tracks_[agent].heard) return;
  tracks_[agent].absent = true;
  tracks_[agent].joins_late = true;
}

void AgentTracks::crash(uint32_t agent, double now) {
  if (agent >= tracks_.size() || tracks_[agent].crashed) {
    return;
  }
  AgentTrack& t = tracks_[agent];
  t.hold = positionAt(t, now, nullptr);
  t.crashed = true;
}

void AgentTracks::hoverAt(uint32_t agent, double now) {
  if (agent >= tracks_.size() || tracks_[agent].crashed) return;
  AgentTrack& t = tracks_[agent];
  t.hold = positionAt(t, now, nullptr);
  t.hovering = true;
}

void AgentTracks::fallFrom(uint32_t agent, double now) {
  if (agent >= tracks_.size() || tracks_[agent].crashed) return;
  AgentTrack& t = tracks_[agent];
  t.hold = positionAt(t, now, nullptr);
  t.falling = true;
  t.fall_start_s = now;
}

namespace {

const char* downReason(const AgentTrack& t) {
  if (t.crashed) return "crashed";
  if (t.joins_late) return "joins late";
  if (t.absent) return "killed (scheduled)";
  return t.heard ? "no new trajectory" : "never heard";
}

}  // namespace

void AgentTracks::updateLiveness(double now, bool started, std::vector<protocol::Event>& events) {
  for (uint32_t id = 0; id < tracks_.size(); ++id) {
    AgentTrack& t = tracks_[id];
    const bool overdue = started && now - t.last_heard_s >= params_.down_after_s;
    Liveness next = Liveness::kUnknown;
    if (t.crashed || t.absent || overdue) {
      next = Liveness::kDown;
    } else if (t.heard) {
      next = Liveness::kUp;
    }
    if (next == t.liveness || next == Liveness::kUnknown) {
      continue;
    }
    t.liveness = next;
    const bool alive = next == Liveness::kUp;
    protocol::Event e;
    e.kind = alive ? protocol::EventKind::kAgentUp : protocol::EventKind::kAgentDown;
    e.sim_time = now;
    e.end_time = now;
    e.agent_id = id;
    e.position = positionAt(t, now, nullptr);
    e.detail = alive ? "trajectory received" : downReason(t);
    events.push_back(std::move(e));
  }
}

Eigen::Vector3d AgentTracks::positionAt(AgentTrack& t, double now,
                                        Eigen::Vector3d* velocity) const {
  if (velocity != nullptr) {
    velocity->setZero();
  }
  if (t.crashed || t.hovering || t.landed) {
    return t.hold;
  }
  if (t.falling) {
    const double dt = std::max(0.0, now - t.fall_start_s);
    const double z = t.hold.z() - 0.5 * params_.gravity_mps2 * dt * dt;
    if (z > params_.rest_z_m) {
      if (velocity != nullptr) velocity->z() = -params_.gravity_mps2 * dt;
      return {t.hold.x(), t.hold.y(), z};
    }
    t.hold.z() = std::min(t.hold.z(), params_.rest_z_m);
    t.landed = true;
    return t.hold;
  }
  if (!t.pending.empty() && t.pending.startTime() <= now) {
    t.current = std::move(t.pending);
    t.pending = planning::Trajectory();
  }
  if (t.current.empty()) {
    return t.start;
  }
  const std::optional<Eigen::Vector3d> p = planning::predictPosition(t.current, now);
  if (!p) {
    return t.start;
  }
  if (velocity != nullptr) {
    *velocity = planning::predictVelocity(t.current, now);
  }
  return *p;
}

void AgentTracks::sample(double now, std::vector<protocol::AgentState>& out) {
  out.resize(tracks_.size());
  const bool noisy = params_.tracking_noise_m > 0.0;
  for (uint32_t id = 0; id < tracks_.size(); ++id) {
    AgentTrack& t = tracks_[id];
    protocol::AgentState& s = out[id];
    s.id = id;
    s.position = positionAt(t, now, &s.velocity);
    if (noisy && !t.crashed) {
      for (int k = 0; k < 3; ++k) {
        s.position[k] += params_.tracking_noise_m * standardNormal(rng_);
      }
    }
    s.flags = t.liveness == Liveness::kDown ? protocol::kAgentDown : 0;
  }
}

void AgentTracks::restore(std::vector<AgentTrack> tracks, double now) {
  if (tracks.size() != tracks_.size()) return;
  tracks_ = std::move(tracks);
  for (AgentTrack& t : tracks_) {
    if (t.liveness == Liveness::kUp) t.last_heard_s = std::max(t.last_heard_s, now);
  }
}

uint32_t AgentTracks::upCount() const {
  uint32_t n = 0;
  for (const AgentTrack& t : tracks_) {
    n += t.liveness == Liveness::kUp ? 1 : 0;
  }
  return n;
}

}  // namespace flip::sim_world
