// The recorder's per-sample metrics (docs/runtime.md, Recorder): e_dist (FLIP Eq. 1) over all and
// over normal agents, Laplacian distance, closest pair and obstacle clearance.
#include "flip/recorder/sample_metrics.hpp"

#include <cmath>

namespace flip::recorder {

const char* toString(SampleStatus status) {
  switch (status) {
    case SampleStatus::kOk:
      return "ok";
    case SampleStatus::kMissingAgents:
      return "missing_agents";
    case SampleStatus::kNoDesired:
      return "no_desired";
    case SampleStatus::kEmpty:
      return "empty";
  }
  return "unknown";
}

SampleEvaluator::SampleEvaluator(const SampleMetricsParams& params) : params_(params) {}

bool SampleEvaluator::setDesired(const Eigen::Matrix3Xd& desired) {
  if (desired.cols() < 1 || !desired.allFinite()) return false;
  desired_ = desired;
  laplacian_ok_ = laplacian_.setDesired(desired_) == planning::LaplacianStatus::kOk;
  const auto n = static_cast<size_t>(desired_.cols());
  positions_.resize(3, desired_.cols());
  present_.assign(n, 0);
  flags_.assign(n, 0);
  all_.reserve(n);
  normal_.reserve(n);
  flying_ids_.reserve(n);
  flying_.reserve(n);
  return true;
}

void SampleEvaluator::setObstacles(std::shared_ptr<const world::CollisionWorld> obstacles) {
  obstacles_ = std::move(obstacles);
}

SampleMetrics SampleEvaluator::evaluate(const protocol::GroundTruth& sample) {
  SampleMetrics m;
  m.sim_time = sample.sim_time;
  const int n = agents();
  if (n == 0) return m;

  // Scatter the sample into slots by agent id; later duplicates of an id win.
  std::fill(present_.begin(), present_.end(), 0);
  for (const protocol::AgentState& a : sample.agents) {
    if (a.id >= static_cast<uint32_t>(n)) {
      ++m.unknown_agents;
      continue;
    }
    if (!a.position.allFinite()) continue;
    positions_.col(a.id) = a.position;
    present_[a.id] = 1;
    flags_[a.id] = a.flags;
  }
  all_.clear();
  normal_.clear();
  flying_ids_.clear();
  flying_.clear();
  for (int i = 0; i < n; ++i) {
    if (present_[static_cast<size_t>(i)] == 0) continue;
    const uint8_t f = flags_[static_cast<size_t>(i)];
    all_.push_back(i);
    m.abnormal_agents += (f & protocol::kAgentAbnormal) != 0 ? 1 : 0;
    m.down_agents += (f & protocol::kAgentDown) != 0 ? 1 : 0;
    m.colliding_agents += (f & protocol::kAgentColliding) != 0 ? 1 : 0;
    // Normal: no fault. An agent that is down only because its broadcasts stopped still flies
    // its last trajectory (docs/metrics.md), so it stays in the normal agents' formation error.
    if ((f & protocol::kAgentAbnormal) == 0) normal_.push_back(i);
    // Crashed (down and abnormal): out of the world's collision checks, so out of the distances
    // too. Down alone (silent or lost broadcasts) it still flies and still counts.
    const bool crashed = (f & protocol::kAgentDown) != 0 && (f & protocol::kAgentAbnormal) != 0;
    if (!crashed) {
      flying_ids_.push_back(i);
      flying_.push_back(positions_.col(i));
    }
  }
  m.agents = static_cast<int>(all_.size());
  m.normal_agents = static_cast<int>(normal_.size());
  if (all_.empty()) {
    m.status = SampleStatus::kEmpty;
    return m;
  }
  m.status = m.agents == n ? SampleStatus::kOk : SampleStatus::kMissingAgents;

  m.e_dist = planning::formationErrorSubset(positions_, desired_, all_);
  m.e_dist_normal = planning::formationErrorSubset(positions_, desired_, normal_);
  if (laplacian_ok_ && m.agents == n) {
    const planning::LaplacianResult l = laplacian_.evaluate(positions_);
    if (l.status == planning::LaplacianStatus::kOk) m.laplacian = l.value;
  }

  if (flying_.size() >= 2) {
    const world::AgentPairCheck pairs = world::checkAgentPairs(flying_, params_.agent_radius_m);
    if (pairs.closest.first >= 0) {
      m.min_agent_distance_m = pairs.closest.distance_m + 2.0 * params_.agent_radius_m;
      m.closest_first = flying_ids_[static_cast<size_t>(pairs.closest.first)];
      m.closest_second = flying_ids_[static_cast<size_t>(pairs.closest.second)];
    }
  }
  if (obstacles_ && params_.compute_clearance && !flying_.empty()) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < flying_.size(); ++k) {
      const world::SphereClearance c =
          obstacles_->sphereClearance(flying_[k], params_.agent_radius_m, params_.max_clearance_m);
      if (!std::isnan(c.clearance_m) && (c.clearance_m < best || m.min_clearance_agent < 0)) {
        best = c.clearance_m;
        m.min_clearance_agent = flying_ids_[k];
      }
    }
    m.min_obstacle_clearance_m = best;
  }
  return m;
}

}  // namespace flip::recorder
