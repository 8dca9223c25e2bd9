// Sample checks: sender admission, shapes, finiteness, ranges and time windows of every message
// type, and the per-writer newest-sequence rule.
#include "flip/protocol/validation.hpp"

#include "flip/protocol/run_layout.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flip::protocol {
namespace {

// s: no run lasts longer (115 days); anything beyond is junk even without a receiver clock.
constexpr double kMaxSimTime = 1e7;

bool finite(double v) { return std::isfinite(v); }
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool simTimeInRange(double t) { return t >= 0.0 && t <= kMaxSimTime; }

bool isAgent(uint32_t id, const ValidationParams& params) {
  return params.agent_count == 0 || id < params.agent_count;
}

}  // namespace

const char* toString(SampleCheck check) {
  switch (check) {
    case SampleCheck::kOk:
      return "ok";
    case SampleCheck::kUnknownSender:
      return "unknown_sender";
    case SampleCheck::kKeyMismatch:
      return "key_mismatch";
    case SampleCheck::kStaleSequence:
      return "stale_sequence";
    case SampleCheck::kBadSize:
      return "bad_size";
    case SampleCheck::kOversized:
      return "oversized";
    case SampleCheck::kNonFinite:
      return "non_finite";
    case SampleCheck::kBadDuration:
      return "bad_duration";
    case SampleCheck::kBadTime:
      return "bad_time";
    case SampleCheck::kContested:
      return "contested";
    case SampleCheck::kRepeat:
      return "repeat";
    case SampleCheck::kUnauthorized:
      return "unauthorized";
    case SampleCheck::kBadValue:
      return "bad_value";
  }
  return "unknown";
}

uint64_t RejectionCounts::rejected() const {
  uint64_t sum = 0;
  for (size_t i = 1; i < kSampleCheckCount; ++i) {
    if (i != static_cast<size_t>(SampleCheck::kRepeat)) sum += by_reason[i];
  }
  return sum;
}

RejectionCounts& RejectionCounts::operator+=(const RejectionCounts& other) {
  accepted += other.accepted;
  for (size_t i = 0; i < kSampleCheckCount; ++i) {
    by_reason[i] += other.by_reason[i];
  }
  return *this;
}

SampleCheck checkSender(const std::optional<SenderId>& sender, PublisherRole role,
                        const ValidationParams& params) {
  if (!sender) {
    return SampleCheck::kUnknownSender;
  }
  if (params.participant_count > 0 && sender->index >= params.participant_count) {
    return SampleCheck::kUnknownSender;
  }
  if (params.agent_count == 0) {
    return SampleCheck::kOk;
  }
  const RunLayout layout{params.agent_count};
  switch (role) {
    case PublisherRole::kAgents:
      return sender->index < layout.agent_count ? SampleCheck::kOk : SampleCheck::kUnauthorized;
    case PublisherRole::kWorld:
      return sender->index == layout.worldIndex() ? SampleCheck::kOk : SampleCheck::kUnauthorized;
    case PublisherRole::kAnyone:
      break;
  }
  return SampleCheck::kOk;
}

SampleCheck checkTrajectoryShape(size_t pieces, size_t coefficient_values,
                                 const ValidationParams& params) {
  if (pieces > static_cast<size_t>(params.max_pieces) ||
      coefficient_values > static_cast<size_t>(params.max_pieces) * 18) {
    return SampleCheck::kOversized;
  }
  if (pieces == 0 || coefficient_values != pieces * 18) {
    return SampleCheck::kBadSize;
  }
  return SampleCheck::kOk;
}

SampleCheck checkTrajectory(const AgentTrajectory& sample, const SenderId& sender,
                            double receiver_now, const ValidationParams& params) {
  if (sample.agent_id != sender.index) {
    return SampleCheck::kKeyMismatch;
  }
  const planning::Trajectory& traj = sample.trajectory;
  const SampleCheck shape = checkTrajectoryShape(static_cast<size_t>(traj.durations().size()),
                                                 static_cast<size_t>(traj.coeffs().size()), params);
  if (shape != SampleCheck::kOk) {
    return shape;
  }
  switch (traj.check()) {
    case planning::TrajectoryCheck::kOk:
      break;
    case planning::TrajectoryCheck::kNoPieces:
    case planning::TrajectoryCheck::kSizeMismatch:
      return SampleCheck::kBadSize;
    case planning::TrajectoryCheck::kNonFinite:
      return SampleCheck::kNonFinite;
    case planning::TrajectoryCheck::kBadDuration:
      return SampleCheck::kBadDuration;
  }
  const PlannerStats& stats = sample.planner;
  if (!finite(sample.stamp) || !finite(stats.plan_time_ms) || !finite(stats.ofps_time_ms) ||
      !finite(sample.network.delay_mean_ms)) {
    return SampleCheck::kNonFinite;
  }
  const double start = traj.startTime();
  if (start < -params.max_start_lag_s || start > kMaxSimTime || !simTimeInRange(sample.stamp)) {
    return SampleCheck::kBadTime;
  }
  if (std::isfinite(receiver_now) && (start > receiver_now + params.max_start_lead_s ||
                                      start < receiver_now - params.max_start_lag_s)) {
    return SampleCheck::kBadTime;
  }
  return SampleCheck::kOk;
}

SampleCheck checkClock(const ClockTick& sample, const ValidationParams& /*params*/) {
  if (!finite(sample.sim_time) || !finite(sample.step) || !finite(sample.rate)) {
    return SampleCheck::kNonFinite;
  }
  if (sample.step < 0.0 || sample.rate <= 0.0) {
    return SampleCheck::kBadValue;
  }
  if (!simTimeInRange(sample.sim_time)) {
    return SampleCheck::kBadTime;
  }
  return SampleCheck::kOk;
}

SampleCheck checkGroundTruth(const GroundTruth& sample, const ValidationParams& params) {
  if (sample.agents.size() > params.max_agents) {
    return SampleCheck::kOversized;
  }
  if (!finite(sample.sim_time)) {
    return SampleCheck::kNonFinite;
  }
  for (const AgentState& agent : sample.agents) {
    if (!finite(agent.position) || !finite(agent.velocity)) {
      return SampleCheck::kNonFinite;
    }
    if (!isAgent(agent.id, params)) {
      return SampleCheck::kBadValue;
    }
  }
  // One entry per agent of the run, each id once: a consumer indexes the agents by id.
  if (params.agent_count > 0 && sample.agents.size() != params.agent_count) {
    return SampleCheck::kBadSize;
  }
  std::vector<uint32_t> ids;
  ids.reserve(sample.agents.size());
  for (const AgentState& agent : sample.agents) ids.push_back(agent.id);
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) {
    return SampleCheck::kBadValue;
  }
  if (!simTimeInRange(sample.sim_time)) {
    return SampleCheck::kBadTime;
  }
  return SampleCheck::kOk;
}

SampleCheck checkObstacleMap(const ObstacleMap& sample, const ValidationParams& params) {
  if (sample.octomap_binary.size() > params.max_map_bytes ||
      sample.source.size() > params.max_text) {
    return SampleCheck::kOversized;
  }
  if (sample.octomap_binary.empty()) {
    return SampleCheck::kBadSize;
  }
  if (!finite(sample.resolution) || !finite(sample.bounds_min) || !finite(sample.bounds_max)) {
    return SampleCheck::kNonFinite;
  }
  if (sample.resolution <= 0.0 || !(sample.bounds_min.array() < sample.bounds_max.array()).all()) {
    return SampleCheck::kBadValue;
  }
  return SampleCheck::kOk;
}

SampleCheck checkEvent(const Event& sample, const ValidationParams& params) {
  if (sample.detail.size() > params.max_text) {
    return SampleCheck::kOversized;
  }
  if (!finite(sample.sim_time) || !finite(sample.end_time) || !finite(sample.position) ||
      !finite(sample.value)) {
    return SampleCheck::kNonFinite;
  }
  const auto kind = static_cast<uint8_t>(sample.kind);
  const auto fault = static_cast<uint8_t>(sample.fault);
  if (kind < 1 || kind > 6 || fault > kMaxFaultKind || !isAgent(sample.agent_id, params)) {
    return SampleCheck::kBadValue;
  }
  if (sample.kind == EventKind::kCollisionAgent &&
      (!isAgent(sample.other_id, params) || sample.other_id == sample.agent_id)) {
    return SampleCheck::kBadValue;
  }
  if (!simTimeInRange(sample.sim_time) || sample.end_time < sample.sim_time ||
      sample.end_time > kMaxSimTime) {
    return SampleCheck::kBadTime;
  }
  return SampleCheck::kOk;
}

SampleCheck checkCommand(const Command& sample, const ValidationParams& params) {
  if (sample.formation.size() > params.max_agents) {
    return SampleCheck::kOversized;
  }
  const auto kind = static_cast<uint8_t>(sample.kind);
  if (sample.kind == CommandKind::kFormationChange &&
      (sample.formation.empty() ||
       (params.agent_count > 0 && sample.formation.size() != params.agent_count))) {
    return SampleCheck::kBadSize;
  }
  const Fault& f = sample.fault;
  if (!finite(sample.sim_time) || !finite(sample.goal) || !finite(f.duration_s) ||
      !finite(f.drift_velocity_mps) || !finite(f.wander_speed_mps) || !finite(f.wander_radius_m)) {
    return SampleCheck::kNonFinite;
  }
  for (const Eigen::Vector3d& p : sample.formation) {
    if (!finite(p)) {
      return SampleCheck::kNonFinite;
    }
  }
  if (kind < 1 || kind > 5 || (sample.target != kNoAgent && !isAgent(sample.target, params))) {
    return SampleCheck::kBadValue;
  }
  const auto fault = static_cast<uint8_t>(f.kind);
  if (sample.kind == CommandKind::kFault &&
      (fault < 1 || fault > kMaxFaultKind || f.duration_s < 0.0 || f.wander_speed_mps < 0.0 ||
       f.wander_radius_m < 0.0)) {
    return SampleCheck::kBadValue;
  }
  if (!simTimeInRange(sample.sim_time)) {
    return SampleCheck::kBadTime;
  }
  return SampleCheck::kOk;
}

SampleCheck SequenceTracker::admit(uint64_t writer, uint64_t seq) {
  ++admissions_;
  auto it = last_.find(writer);
  if (it == last_.end()) {
    if (max_writers_ > 0 && last_.size() >= max_writers_) {
      last_.erase(std::min_element(last_.begin(), last_.end(), [](const auto& a, const auto& b) {
        return a.second.accepted_at < b.second.accepted_at;
      }));
    }
    last_.emplace(writer, Entry{seq, admissions_});
    return SampleCheck::kOk;
  }
  Entry& last = it->second;
  if (seq == last.seq) {
    return SampleCheck::kRepeat;
  }
  if (seq < last.seq) {
    return SampleCheck::kStaleSequence;
  }
  if (seq - last.seq > max_jump_) {
    return SampleCheck::kBadValue;
  }
  last = Entry{seq, admissions_};
  return SampleCheck::kOk;
}

SampleCheck SourceArbiter::admit(uint32_t key, uint64_t writer, int64_t now_ns) {
  auto [it, fresh] = speakers_.try_emplace(key, Speaker{writer, now_ns});
  Speaker& speaker = it->second;
  if (!fresh && speaker.writer != writer) {
    if (now_ns - speaker.last_ns < takeover_after_ns_) {
      return SampleCheck::kContested;
    }
    speaker.writer = writer;
    ++takeovers_;
  }
  speaker.last_ns = std::max(speaker.last_ns, now_ns);
  return SampleCheck::kOk;
}

}  // namespace flip::protocol
