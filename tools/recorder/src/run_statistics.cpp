// Run aggregates: Welford statistics, planning and network statistics per agent, collision
// start counting and the time averages of the metric rows.
#include "flip/recorder/run_statistics.hpp"

#include "flip/planning/planner.hpp"
#include "flip/protocol/agent_status.hpp"

#include <algorithm>
#include <cmath>

namespace flip::recorder {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void RunningStats::add(double x) {
  if (!std::isfinite(x)) {
    ++skipped_;
    return;
  }
  ++count_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta * (x - mean_);
  min_ = std::min(min_, x);
  max_ = std::max(max_, x);
}

double RunningStats::mean() const { return count_ > 0 ? mean_ : kNaN; }
double RunningStats::stddev() const {
  return count_ > 0 ? std::sqrt(std::max(0.0, m2_ / static_cast<double>(count_))) : kNaN;
}
double RunningStats::min() const { return count_ > 0 ? min_ : kNaN; }
double RunningStats::max() const { return count_ > 0 ? max_ : kNaN; }

void NetworkTotals::add(const protocol::NetworkStats& stats) {
  ++processes;
  datagrams_received += stats.datagrams_received;
  datagrams_dropped += stats.datagrams_dropped;
  datagrams_delayed += stats.datagrams_delayed;
  samples_accepted += stats.samples_accepted;
  samples_rejected += stats.samples_rejected;
}

protocol::NetworkStats combined(const protocol::NetworkStats& a, const protocol::NetworkStats& b) {
  protocol::NetworkStats c;
  c.datagrams_received = a.datagrams_received + b.datagrams_received;
  c.datagrams_dropped = a.datagrams_dropped + b.datagrams_dropped;
  c.datagrams_delayed = a.datagrams_delayed + b.datagrams_delayed;
  if (c.datagrams_delayed > 0) {
    c.delay_mean_ms = (a.delay_mean_ms * static_cast<double>(a.datagrams_delayed) +
                       b.delay_mean_ms * static_cast<double>(b.datagrams_delayed)) /
                      static_cast<double>(c.datagrams_delayed);
  }
  c.samples_accepted = a.samples_accepted + b.samples_accepted;
  c.samples_rejected = a.samples_rejected + b.samples_rejected;
  return c;
}

void PlanningStatistics::restoreNetwork(int agent, const protocol::NetworkStats& stats) {
  if (agent < 0 || agent >= agents()) return;
  AgentPlanning& a = agents_[static_cast<size_t>(agent)];
  a.has_network = true;
  a.network = stats;
}

PlanningStatistics::PlanningStatistics(int agents, size_t max_latency_samples)
    : agents_(static_cast<size_t>(std::max(agents, 0))),
      max_latency_samples_(max_latency_samples) {}

bool PlanningStatistics::add(const protocol::AgentTrajectory& trajectory,
                             const TrajectoryReceipt& receipt) {
  if (trajectory.agent_id >= agents_.size()) return false;
  AgentPlanning& a = agents_[trajectory.agent_id];
  ++a.trajectories;
  a.last_seq = trajectory.seq;
  a.last_status = trajectory.planner.status;
  a.has_network = true;
  a.network = trajectory.network;
  if (!receipt.after_start) return true;

  a.age_s.add(receipt.age_s);
  age_s_.add(receipt.age_s);
  a.latency_ms.add(receipt.latency_ms);
  latency_ms_.add(receipt.latency_ms);
  if (std::isfinite(receipt.latency_ms) && latencies_.size() < max_latency_samples_) {
    latencies_.push_back(receipt.latency_ms);
  }
  // A hold at the goal (planning::PlanStatus::kHolding) is a success without an optimization:
  // counted as neither a plan nor a failure, so it does not dilute the planning-time statistics.
  const auto status = static_cast<planning::PlanStatus>(trajectory.planner.status);
  if (protocol::isPlanStatusCode(trajectory.planner.status) &&
      status != planning::PlanStatus::kHolding) {
    ++a.plans;
    ++plans_;
    if (!planning::isUsable(status)) {
      ++a.plan_failures;
      ++failures_;
    }
    a.plan_ms.add(trajectory.planner.plan_time_ms);
    a.ofps_ms.add(trajectory.planner.ofps_time_ms);
    plan_ms_.add(trajectory.planner.plan_time_ms);
  }
  return true;
}

double PlanningStatistics::latencyQuantile(double q) const {
  if (latencies_.empty() || !(q >= 0.0 && q <= 1.0)) return kNaN;
  const double pos = q * static_cast<double>(latencies_.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, latencies_.size() - 1);
  const auto lo_it = latencies_.begin() + static_cast<std::ptrdiff_t>(lo);
  std::nth_element(latencies_.begin(), lo_it, latencies_.end());
  const double lo_value = *lo_it;
  if (hi == lo) return lo_value;
  const double hi_value = *std::min_element(lo_it + 1, latencies_.end());
  return lo_value + (pos - static_cast<double>(lo)) * (hi_value - lo_value);
}

NetworkTotals PlanningStatistics::network(const protocol::NetworkStats* own) const {
  NetworkTotals totals;
  for (const AgentPlanning& a : agents_) {
    if (a.has_network) totals.add(a.network);
  }
  if (own != nullptr) totals.add(*own);
  return totals;
}

bool CollisionCounter::add(const protocol::Event& event) {
  const bool obstacle = event.kind == protocol::EventKind::kCollisionObstacle;
  if (!obstacle && event.kind != protocol::EventKind::kCollisionAgent) return false;
  const uint32_t other = obstacle ? protocol::kNoAgent : event.other_id;
  const Key key{static_cast<uint8_t>(event.kind), std::min(event.agent_id, other),
                std::max(event.agent_id, other)};
  if (event.end_time > event.sim_time) {
    open_.erase(key);
    return false;
  }
  const auto it = open_.find(key);
  if (it != open_.end() && it->second == event.sim_time) return false;
  open_[key] = event.sim_time;
  (obstacle ? obstacle_ : agent_) += 1;
  return true;
}

void TimeSeriesStats::add(const SampleMetrics& row) {
  ++rows_;
  e_dist_.add(row.e_dist);
  e_dist_normal_.add(row.e_dist_normal);
  laplacian_.add(row.laplacian);
  agent_distance_.add(row.min_agent_distance_m);
  clearance_.add(row.min_obstacle_clearance_m);
}

}  // namespace flip::recorder
