// Aggregates over a run: running mean/std, planning statistics and network counters from the
// received trajectories, collision start events, and the time averages of the metric rows.
#pragma once

#include "flip/protocol/messages.hpp"
#include "flip/recorder/sample_metrics.hpp"

#include <cstdint>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

namespace flip::recorder {

// Mean, population standard deviation, minimum and maximum by Welford's update. Non-finite
// values are not added (they are counted in skipped()).
class RunningStats {
 public:
  void add(double x);
  uint64_t count() const { return count_; }
  uint64_t skipped() const { return skipped_; }
  double mean() const;    // NaN when empty
  double stddev() const;  // NaN when empty, 0 for one value
  double min() const;     // NaN when empty
  double max() const;     // NaN when empty

 private:
  uint64_t count_ = 0;
  uint64_t skipped_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
};

// What one received trajectory contributes, besides the message itself.
struct TrajectoryReceipt {
  double age_s = std::numeric_limits<double>::quiet_NaN();       // recorder sim time - stamp (s)
  double latency_ms = std::numeric_limits<double>::quiet_NaN();  // receive - publish wall (ms)
  bool after_start = false;  // received after the clock started: counts in the summary
};

// Per agent: what its trajectories reported.
struct AgentPlanning {
  uint64_t trajectories = 0;  // accepted trajectories (any status, any time)
  // After the start, with a planner status code (< 100) other than PlanStatus::kHolding (a hold
  // at the goal runs no optimization): replans.
  uint64_t plans = 0;
  uint64_t plan_failures = 0;  // of those, not planning::isUsable
  RunningStats plan_ms;        // PlannerStats::plan_time_ms of the replans
  RunningStats ofps_ms;        // PlannerStats::ofps_time_ms of the replans
  RunningStats age_s;          // message age in sim seconds, after the start
  RunningStats latency_ms;     // wall latency, after the start
  uint32_t last_seq = 0;
  uint8_t last_status = 0;
  bool has_network = false;
  protocol::NetworkStats network;  // the latest received (counters are cumulative)
};

// Sums of NetworkStats over processes (each counted once, with its latest counters).
struct NetworkTotals {
  int processes = 0;  // processes whose counters are in the sums
  uint64_t datagrams_received = 0;
  uint64_t datagrams_dropped = 0;  // by the emulated network
  uint64_t datagrams_delayed = 0;  // by the emulated latency
  uint64_t samples_accepted = 0;
  uint64_t samples_rejected = 0;  // by validation
  uint64_t messagesDropped() const { return datagrams_dropped + samples_rejected; }
  void add(const protocol::NetworkStats& stats);
};

// Counters of one process over two lives (a restarted recorder's before and since its restart).
protocol::NetworkStats combined(const protocol::NetworkStats& a, const protocol::NetworkStats& b);

class PlanningStatistics {
 public:
  // agents: N; trajectories of other ids are ignored. max_latency_samples bounds the memory
  // kept for the latency percentiles (8 bytes each); later samples only update the means.
  explicit PlanningStatistics(int agents, size_t max_latency_samples = size_t{1} << 21);

  // False (ignored) when agent_id is out of range.
  bool add(const protocol::AgentTrajectory& trajectory, const TrajectoryReceipt& receipt);

  int agents() const { return static_cast<int>(agents_.size()); }
  const AgentPlanning& agent(int id) const { return agents_[static_cast<size_t>(id)]; }
  const RunningStats& planTime() const { return plan_ms_; }  // pooled over every replan
  const RunningStats& age() const { return age_s_; }
  const RunningStats& latency() const { return latency_ms_; }
  uint64_t plans() const { return plans_; }
  uint64_t planFailures() const { return failures_; }
  // q in [0, 1] of the kept wall latencies (ms), linear between order statistics; NaN if none.
  double latencyQuantile(double q) const;
  // Sets an agent's latest counters (a restarted recorder reads them back from network.csv).
  void restoreNetwork(int agent, const protocol::NetworkStats& stats);
  // The agents' latest counters, plus `own` (the recorder's) when given.
  NetworkTotals network(const protocol::NetworkStats* own = nullptr) const;

 private:
  std::vector<AgentPlanning> agents_;
  RunningStats plan_ms_;
  RunningStats age_s_;
  RunningStats latency_ms_;
  uint64_t plans_ = 0;
  uint64_t failures_ = 0;
  size_t max_latency_samples_;
  mutable std::vector<double> latencies_;  // reordered by latencyQuantile
};

// Counts collision start events. The world sends a start (end_time == sim_time) and, when the
// contact ends, a second event with end_time > sim_time. A start that repeats the open contact's
// sim_time is a duplicate and not counted; one with a new sim_time is a new contact.
class CollisionCounter {
 public:
  // True when `event` is a collision start that was counted.
  bool add(const protocol::Event& event);
  int obstacleCollisions() const { return obstacle_; }
  int agentCollisions() const { return agent_; }
  int total() const { return obstacle_ + agent_; }
  size_t open() const { return open_.size(); }  // contacts started and not ended

 private:
  using Key = std::tuple<uint8_t, uint32_t, uint32_t>;  // kind, lower id, higher id
  std::map<Key, double> open_;                          // -> start sim time
  int obstacle_ = 0;
  int agent_ = 0;
};

// Time averages over the metric rows after the start (one row per recorder period).
class TimeSeriesStats {
 public:
  void add(const SampleMetrics& row);
  int rows() const { return rows_; }
  const planning::FormationErrorAverage& eDist() const { return e_dist_; }
  const planning::FormationErrorAverage& eDistNormal() const { return e_dist_normal_; }
  const RunningStats& laplacian() const { return laplacian_; }
  const RunningStats& agentDistance() const { return agent_distance_; }
  const RunningStats& clearance() const { return clearance_; }  // finite clearances only

 private:
  int rows_ = 0;
  planning::FormationErrorAverage e_dist_;
  planning::FormationErrorAverage e_dist_normal_;
  RunningStats laplacian_;
  RunningStats agent_distance_;
  RunningStats clearance_;
};

}  // namespace flip::recorder
