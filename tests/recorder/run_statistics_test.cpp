// Run aggregates: Welford against two-pass sums, planning statistics from trajectories (only
// replans after the start count), the latest cumulative network counters per agent, latency
// quantiles, and collision start counting.
#include "flip/recorder/run_statistics.hpp"

#include "flip/planning/planner.hpp"
#include "flip/protocol/agent_status.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace flip::recorder {
namespace {

double twoPassMean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double twoPassStd(const std::vector<double>& v) {
  const double m = twoPassMean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

protocol::AgentTrajectory trajectory(uint32_t id, uint32_t seq, uint8_t status, double plan_ms) {
  protocol::AgentTrajectory t;
  t.agent_id = id;
  t.seq = seq;
  t.planner.status = status;
  t.planner.plan_time_ms = plan_ms;
  t.planner.ofps_time_ms = plan_ms / 4.0;
  return t;
}

TEST(RunningStatsTest, MatchesTwoPassMeanAndStdAndSkipsNonFinite) {
  std::mt19937_64 rng = flip_test::seededRng(17);
  std::lognormal_distribution<double> d(1.0, 0.8);
  std::vector<double> values;
  RunningStats s;
  for (int i = 0; i < 1000; ++i) {
    values.push_back(d(rng) + 1e6);  // a large offset: the naive sum-of-squares would lose it
    s.add(values.back());
  }
  s.add(std::nan(""));
  s.add(std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.count(), 1000u);
  EXPECT_EQ(s.skipped(), 2u);
  EXPECT_NEAR(s.mean(), twoPassMean(values), 1e-6);
  EXPECT_NEAR(s.stddev(), twoPassStd(values), 1e-6);
  EXPECT_EQ(s.min(), *std::min_element(values.begin(), values.end()));
  EXPECT_EQ(s.max(), *std::max_element(values.begin(), values.end()));
  EXPECT_TRUE(std::isnan(RunningStats().mean()));
}

TEST(PlanningStatisticsTest, CountsOnlyReplansAfterTheStartAndTheirFailures) {
  std::mt19937_64 rng = flip_test::seededRng(23);
  std::uniform_real_distribution<double> ms(2.0, 40.0);
  PlanningStatistics stats(3);
  TrajectoryReceipt before;
  before.after_start = false;
  EXPECT_TRUE(
      stats.add(trajectory(0, 1, protocol::toCode(protocol::AgentStatus::kReady), 0.0), before));
  EXPECT_TRUE(stats.add(trajectory(1, 1, 0, 99.0), before));  // a replan, but before the start

  std::vector<double> plan_times;
  std::vector<double> agent1;
  TrajectoryReceipt after;
  after.after_start = true;
  uint64_t failures = 0;
  uint64_t agent0_trajectories = 1;  // the one before the start
  for (uint32_t seq = 2; seq < 60; ++seq) {
    const uint32_t id = seq % 3;
    agent0_trajectories += id == 0 ? 1 : 0;
    const uint8_t status =
        seq % 7 == 0 ? 3 : (seq % 11 == 0 ? protocol::toCode(protocol::AgentStatus::kAbnormal) : 0);
    const double t = ms(rng);
    stats.add(trajectory(id, seq, status, t), after);
    if (protocol::isPlanStatusCode(status)) {
      plan_times.push_back(t);
      if (id == 1) agent1.push_back(t);
      failures += status != 0 ? 1 : 0;
    }
  }
  EXPECT_EQ(stats.plans(), plan_times.size());
  EXPECT_EQ(stats.planFailures(), failures);
  EXPECT_GT(failures, 0u);
  EXPECT_NEAR(stats.planTime().mean(), twoPassMean(plan_times), 1e-9);
  EXPECT_NEAR(stats.planTime().stddev(), twoPassStd(plan_times), 1e-9);
  EXPECT_NEAR(stats.agent(1).plan_ms.mean(), twoPassMean(agent1), 1e-9);
  EXPECT_EQ(stats.agent(0).trajectories, agent0_trajectories);
  EXPECT_FALSE(stats.add(trajectory(3, 1, 0, 1.0), after));
}

TEST(PlanningStatisticsTest, HoldsAtTheGoalAreNeitherPlansNorFailures) {
  PlanningStatistics stats(1);
  TrajectoryReceipt r;
  r.after_start = true;
  const auto code = [](planning::PlanStatus s) { return static_cast<uint8_t>(s); };
  stats.add(trajectory(0, 1, code(planning::PlanStatus::kOk), 20.0), r);
  stats.add(trajectory(0, 2, code(planning::PlanStatus::kHolding), 0.1), r);
  stats.add(trajectory(0, 3, code(planning::PlanStatus::kAgentCollision), 30.0), r);
  EXPECT_EQ(stats.plans(), 2u);
  EXPECT_EQ(stats.planFailures(), 1u);
  EXPECT_DOUBLE_EQ(stats.planTime().mean(), 25.0);
  EXPECT_EQ(stats.agent(0).trajectories, 3u);
}

TEST(PlanningStatisticsTest, KeepsTheLatestCumulativeCountersOfEachAgent) {
  PlanningStatistics stats(2);
  TrajectoryReceipt r;
  r.after_start = true;
  for (uint32_t seq = 1; seq <= 5; ++seq) {
    for (uint32_t id = 0; id < 2; ++id) {
      protocol::AgentTrajectory t = trajectory(id, seq, 0, 1.0);
      t.network.datagrams_received = 100 * seq + id;
      t.network.datagrams_dropped = 10 * seq;
      t.network.datagrams_delayed = 3 * seq;
      t.network.samples_rejected = seq + id;
      stats.add(t, r);
    }
  }
  protocol::NetworkStats own;
  own.datagrams_dropped = 7;
  own.samples_rejected = 2;
  own.datagrams_delayed = 1;
  const NetworkTotals with_own = stats.network(&own);
  EXPECT_EQ(with_own.processes, 3);
  EXPECT_EQ(with_own.datagrams_dropped, 50u + 50u + 7u);
  EXPECT_EQ(with_own.samples_rejected, 5u + 6u + 2u);
  EXPECT_EQ(with_own.messagesDropped(), 107u + 13u);
  EXPECT_EQ(with_own.datagrams_delayed, 15u + 15u + 1u);
  EXPECT_EQ(stats.network().processes, 2);
}

TEST(PlanningStatisticsTest, LatencyQuantilesInterpolateTheOrderStatistics) {
  std::mt19937_64 rng = flip_test::seededRng(31);
  std::exponential_distribution<double> d(0.5);
  PlanningStatistics stats(1);
  std::vector<double> latencies;
  TrajectoryReceipt r;
  r.after_start = true;
  for (uint32_t seq = 1; seq <= 501; ++seq) {
    r.latency_ms = d(rng);
    latencies.push_back(r.latency_ms);
    stats.add(trajectory(0, seq, 0, 1.0), r);
  }
  std::sort(latencies.begin(), latencies.end());
  EXPECT_DOUBLE_EQ(stats.latencyQuantile(0.5), latencies[250]);
  const double pos = 0.99 * 500.0;
  const auto lo = static_cast<size_t>(pos);
  const double expected = latencies[lo] + (pos - lo) * (latencies[lo + 1] - latencies[lo]);
  EXPECT_NEAR(stats.latencyQuantile(0.99), expected, 1e-12);
  EXPECT_DOUBLE_EQ(stats.latencyQuantile(1.0), latencies.back());
  EXPECT_TRUE(std::isnan(stats.latencyQuantile(1.5)));
  EXPECT_TRUE(std::isnan(PlanningStatistics(1).latencyQuantile(0.5)));
}

protocol::Event collision(protocol::EventKind kind, uint32_t a, uint32_t b, double t, double end) {
  protocol::Event e;
  e.kind = kind;
  e.agent_id = a;
  e.other_id = b;
  e.sim_time = t;
  e.end_time = end;
  return e;
}

TEST(CollisionCounterTest, CountsEachContactOnceFromItsStartEvent) {
  using protocol::EventKind;
  CollisionCounter c;
  EXPECT_TRUE(c.add(collision(EventKind::kCollisionAgent, 3, 5, 1.0, 1.0)));
  EXPECT_FALSE(c.add(collision(EventKind::kCollisionAgent, 5, 3, 1.0, 1.0)));  // same contact
  EXPECT_EQ(c.open(), 1u);
  EXPECT_FALSE(c.add(collision(EventKind::kCollisionAgent, 3, 5, 1.0, 1.4)));  // its end
  EXPECT_EQ(c.open(), 0u);
  EXPECT_TRUE(c.add(collision(EventKind::kCollisionAgent, 3, 5, 2.0, 2.0)));  // a new one
  EXPECT_TRUE(c.add(collision(EventKind::kCollisionObstacle, 3, protocol::kNoAgent, 2.0, 2.0)));
  EXPECT_TRUE(c.add(collision(EventKind::kCollisionObstacle, 4, protocol::kNoAgent, 2.0, 2.0)));
  // A start at a new time while the old contact is open: its end was lost, so it is new.
  EXPECT_TRUE(c.add(collision(EventKind::kCollisionObstacle, 4, protocol::kNoAgent, 3.0, 3.0)));
  protocol::Event fault;
  fault.kind = EventKind::kFaultStart;
  EXPECT_FALSE(c.add(fault));
  EXPECT_EQ(c.agentCollisions(), 2);
  EXPECT_EQ(c.obstacleCollisions(), 3);
  EXPECT_EQ(c.total(), 5);
}

TEST(TimeSeriesStatsTest, AveragesOnlyRowsWithValues) {
  TimeSeriesStats s;
  SampleMetrics m;
  m.e_dist.status = planning::FormationErrorStatus::kOk;
  m.e_dist.value = 0.2;
  m.e_dist_normal = m.e_dist;
  m.laplacian = 0.01;
  m.min_agent_distance_m = 1.5;
  m.min_obstacle_clearance_m = 0.8;
  s.add(m);
  m.e_dist.value = 0.4;
  m.e_dist_normal.status = planning::FormationErrorStatus::kTooFewAgents;
  m.e_dist_normal.value = std::nan("");
  m.min_agent_distance_m = 0.9;
  m.min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  s.add(m);
  EXPECT_EQ(s.rows(), 2);
  EXPECT_NEAR(s.eDist().mean(), 0.3, 1e-12);
  EXPECT_NEAR(s.eDistNormal().mean(), 0.2, 1e-12);
  EXPECT_EQ(s.eDistNormal().skipped(), 1);
  EXPECT_DOUBLE_EQ(s.agentDistance().min(), 0.9);
  EXPECT_DOUBLE_EQ(s.clearance().min(), 0.8);
}

}  // namespace
}  // namespace flip::recorder
