// Tests of sample validation (no DDS): every check of every message type, sender admission and
// the per-writer newest-sequence rule.
#include "flip/protocol/validation.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace flip::protocol {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ValidationParams params() {
  ValidationParams p;
  p.agent_count = 4;
  p.participant_count = 7;
  return p;
}

AgentTrajectory trajectory(uint32_t agent, double start, int pieces = 3, uint32_t seed = 1) {
  std::mt19937_64 rng = flip_test::seededRng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd durations = Eigen::VectorXd::Constant(pieces, 0.5);
  planning::Coefficients c(6 * pieces, 3);
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    c.data()[i] = u(rng);
  }
  AgentTrajectory t;
  t.agent_id = agent;
  t.seq = 5;
  t.stamp = start - 0.2;
  t.trajectory = planning::Trajectory(start, durations, c);
  return t;
}

SampleCheck check(const AgentTrajectory& t, double now = 10.0) {
  return checkTrajectory(t, SenderId{t.agent_id, 1}, now, params());
}

TEST(ValidationTest, AcceptsAValidTrajectory) {
  EXPECT_EQ(check(trajectory(2, 10.5)), SampleCheck::kOk);
  EXPECT_EQ(check(trajectory(2, 10.5), kNaN), SampleCheck::kOk);
}

TEST(ValidationTest, RejectsUnknownSenders) {
  const ValidationParams p = params();  // 4 agents (0-3), world 4, recorder 5, one tool 6
  EXPECT_EQ(checkSender(std::nullopt, PublisherRole::kAnyone, p), SampleCheck::kUnknownSender);
  EXPECT_EQ(checkSender(SenderId{7, 1}, PublisherRole::kAnyone, p), SampleCheck::kUnknownSender);
  EXPECT_EQ(checkSender(SenderId{7, 1}, PublisherRole::kWorld, p), SampleCheck::kUnknownSender);
  EXPECT_EQ(checkSender(SenderId{6, 1}, PublisherRole::kAnyone, p), SampleCheck::kOk);
}

TEST(ValidationTest, EachTopicTakesOnlyItsPublishersRole) {
  const ValidationParams p = params();
  EXPECT_EQ(checkSender(SenderId{3, 1}, PublisherRole::kAgents, p), SampleCheck::kOk);
  EXPECT_EQ(checkSender(SenderId{4, 1}, PublisherRole::kAgents, p), SampleCheck::kUnauthorized);
  EXPECT_EQ(checkSender(SenderId{6, 1}, PublisherRole::kAgents, p), SampleCheck::kUnauthorized);
  EXPECT_EQ(checkSender(SenderId{4, 1}, PublisherRole::kWorld, p), SampleCheck::kOk);
  for (uint32_t index : {0u, 3u, 5u, 6u}) {  // agents, the recorder, a tool
    EXPECT_EQ(checkSender(SenderId{index, 1}, PublisherRole::kWorld, p), SampleCheck::kUnauthorized)
        << index;
  }
  // A reader that does not know the run's layout cannot tell roles apart.
  ValidationParams open;
  EXPECT_EQ(checkSender(SenderId{0, 1}, PublisherRole::kWorld, open), SampleCheck::kOk);
  EXPECT_STREQ(toString(SampleCheck::kUnauthorized), "unauthorized");
}

TEST(ValidationTest, RejectsATrajectoryWhoseKeyIsNotTheSender) {
  const AgentTrajectory t = trajectory(2, 10.5);
  EXPECT_EQ(checkTrajectory(t, SenderId{3, 1}, 10.0, params()), SampleCheck::kKeyMismatch);
}

TEST(ValidationTest, RejectsWrongSizesAndOversizedTrajectories) {
  const ValidationParams p = params();
  EXPECT_EQ(checkTrajectoryShape(3, 54, p), SampleCheck::kOk);
  EXPECT_EQ(checkTrajectoryShape(0, 0, p), SampleCheck::kBadSize);
  EXPECT_EQ(checkTrajectoryShape(3, 53, p), SampleCheck::kBadSize);
  EXPECT_EQ(checkTrajectoryShape(3, 72, p), SampleCheck::kBadSize);
  EXPECT_EQ(checkTrajectoryShape(p.max_pieces + 1, 18 * (p.max_pieces + 1), p),
            SampleCheck::kOversized);
  EXPECT_EQ(checkTrajectoryShape(1, 18 * p.max_pieces + 1, p), SampleCheck::kOversized);
  AgentTrajectory t = trajectory(1, 10.5);
  t.trajectory =
      planning::Trajectory(10.5, Eigen::VectorXd::Constant(2, 0.5), planning::Coefficients(18, 3));
  EXPECT_EQ(check(t), SampleCheck::kBadSize);
}

TEST(ValidationTest, RejectsNonFiniteCoefficientsTimesAndStatistics) {
  for (int field = 0; field < 5; ++field) {
    AgentTrajectory t = trajectory(1, 10.5);
    planning::Coefficients c = t.trajectory.coeffs();
    Eigen::VectorXd d = t.trajectory.durations();
    double start = t.trajectory.startTime();
    switch (field) {
      case 0:
        c(7, 2) = kNaN;
        break;
      case 1:
        d(1) = kInf;
        break;
      case 2:
        start = kNaN;
        break;
      case 3:
        t.stamp = kInf;
        break;
      case 4:
        t.planner.plan_time_ms = kNaN;
        break;
    }
    t.trajectory = planning::Trajectory(start, d, c);
    EXPECT_EQ(check(t), SampleCheck::kNonFinite) << "field " << field;
  }
}

TEST(ValidationTest, RejectsNonPositiveAndHugeDurations) {
  for (double bad : {-0.5, 0.0, 1e-6, 2e3}) {
    AgentTrajectory t = trajectory(1, 10.5);
    Eigen::VectorXd d = t.trajectory.durations();
    d(2) = bad;
    t.trajectory = planning::Trajectory(10.5, d, t.trajectory.coeffs());
    EXPECT_EQ(check(t), SampleCheck::kBadDuration) << bad;
  }
}

TEST(ValidationTest, RejectsStartTimesFarFromTheReceiverClock) {
  const ValidationParams p = params();
  EXPECT_EQ(check(trajectory(1, 10.0 + p.max_start_lead_s + 0.1)), SampleCheck::kBadTime);
  EXPECT_EQ(check(trajectory(1, 10.0 - p.max_start_lag_s - 0.1)), SampleCheck::kBadTime);
  EXPECT_EQ(check(trajectory(1, 10.0 + p.max_start_lead_s - 0.1)), SampleCheck::kOk);
  // Absurd times are rejected even before the receiver has a clock.
  EXPECT_EQ(check(trajectory(1, 1e12), kNaN), SampleCheck::kBadTime);
  EXPECT_EQ(check(trajectory(1, -1e3), kNaN), SampleCheck::kBadTime);
}

TEST(ValidationTest, SequenceTrackerAcceptsOnlyNewerSequencesPerWriter) {
  SequenceTracker tracker;
  EXPECT_EQ(tracker.admit(1, 10), SampleCheck::kOk);
  EXPECT_EQ(tracker.admit(1, 10), SampleCheck::kRepeat);
  EXPECT_EQ(tracker.admit(1, 9), SampleCheck::kStaleSequence);
  EXPECT_EQ(tracker.admit(1, 11), SampleCheck::kOk);
  EXPECT_EQ(tracker.admit(1, 11), SampleCheck::kRepeat);
  EXPECT_EQ(tracker.admit(2, 0), SampleCheck::kOk);  // a restarted writer starts afresh
  EXPECT_EQ(tracker.admit(1, 10), SampleCheck::kStaleSequence);
  EXPECT_EQ(tracker.writers(), 2u);
}

TEST(ValidationTest, OneForgedHugeSequenceCannotLockAWriterOut) {
  SequenceTracker tracker(16, 1000);
  EXPECT_EQ(tracker.admit(1, 10), SampleCheck::kOk);
  EXPECT_EQ(tracker.admit(1, UINT64_MAX), SampleCheck::kBadValue);  // dropped, not remembered
  EXPECT_EQ(tracker.admit(1, 11), SampleCheck::kOk);
  EXPECT_EQ(tracker.admit(1, 1011), SampleCheck::kOk);  // a gap of lost samples is fine
  EXPECT_EQ(tracker.admit(1, 2012), SampleCheck::kBadValue);
}

TEST(ValidationTest, AFloodOfNewWritersKeepsTheTableBoundedAndTheActiveWriters) {
  SequenceTracker tracker(4);
  EXPECT_EQ(tracker.admit(100, 1), SampleCheck::kOk);
  for (uint64_t w = 0; w < 1000; ++w) {
    EXPECT_EQ(tracker.admit(100, w + 2), SampleCheck::kOk);  // the legitimate writer keeps going
    tracker.admit(1000 + w, 5);                              // forged GUIDs, one sample each
    ASSERT_LE(tracker.writers(), 4u);
  }
  // The active writer was never the one accepted longest ago, so it is still known.
  EXPECT_EQ(tracker.admit(100, 1001), SampleCheck::kRepeat);
}

TEST(ValidationTest, ChecksClockTicks) {
  const ValidationParams p = params();
  ClockTick c;
  c.sim_time = 3.0;
  c.step = 0.01;
  c.rate = 0.5;
  EXPECT_EQ(checkClock(c, p), SampleCheck::kOk);
  ClockTick bad = c;
  bad.sim_time = kNaN;
  EXPECT_EQ(checkClock(bad, p), SampleCheck::kNonFinite);
  bad = c;
  bad.rate = 0.0;
  EXPECT_EQ(checkClock(bad, p), SampleCheck::kBadValue);
  bad = c;
  bad.sim_time = -1.0;
  EXPECT_EQ(checkClock(bad, p), SampleCheck::kBadTime);
}

TEST(ValidationTest, ChecksGroundTruth) {
  ValidationParams p = params();
  GroundTruth g;
  g.sim_time = 1.0;
  g.agents.resize(4);
  for (uint32_t i = 0; i < 4; ++i) {
    g.agents[i].id = i;
  }
  EXPECT_EQ(checkGroundTruth(g, p), SampleCheck::kOk);
  GroundTruth bad = g;
  bad.agents[2].velocity.y() = kInf;
  EXPECT_EQ(checkGroundTruth(bad, p), SampleCheck::kNonFinite);
  bad = g;
  bad.agents[3].id = 4;
  EXPECT_EQ(checkGroundTruth(bad, p), SampleCheck::kBadValue);
  bad = g;
  bad.agents[3].id = 1;  // agent 1 twice, agent 3 missing
  EXPECT_EQ(checkGroundTruth(bad, p), SampleCheck::kBadValue);
  bad = g;
  bad.agents.pop_back();  // incomplete: 3 of the run's 4 agents
  EXPECT_EQ(checkGroundTruth(bad, p), SampleCheck::kBadSize);
  ValidationParams any;  // a tool that does not know the run: any count, ids still unique
  EXPECT_EQ(checkGroundTruth(bad, any), SampleCheck::kOk);
  bad.agents[2].id = 0;
  EXPECT_EQ(checkGroundTruth(bad, any), SampleCheck::kBadValue);
  p.max_agents = 3;
  EXPECT_EQ(checkGroundTruth(g, p), SampleCheck::kOversized);
}

TEST(ValidationTest, ChecksObstacleMaps) {
  ValidationParams p = params();
  ObstacleMap m;
  m.resolution = 0.1;
  m.bounds_min = {-10, -10, 0};
  m.bounds_max = {10, 10, 5};
  m.octomap_binary.assign(100, 1);
  EXPECT_EQ(checkObstacleMap(m, p), SampleCheck::kOk);
  ObstacleMap bad = m;
  bad.octomap_binary.clear();
  EXPECT_EQ(checkObstacleMap(bad, p), SampleCheck::kBadSize);
  bad = m;
  bad.bounds_max.z() = -1;
  EXPECT_EQ(checkObstacleMap(bad, p), SampleCheck::kBadValue);
  bad = m;
  bad.resolution = kNaN;
  EXPECT_EQ(checkObstacleMap(bad, p), SampleCheck::kNonFinite);
  p.max_map_bytes = 99;
  EXPECT_EQ(checkObstacleMap(m, p), SampleCheck::kOversized);
}

TEST(ValidationTest, ChecksEvents) {
  const ValidationParams p = params();
  Event e;
  e.kind = EventKind::kCollisionAgent;
  e.sim_time = 4.0;
  e.end_time = 4.5;
  e.agent_id = 1;
  e.other_id = 2;
  EXPECT_EQ(checkEvent(e, p), SampleCheck::kOk);
  Event bad = e;
  bad.other_id = 1;
  EXPECT_EQ(checkEvent(bad, p), SampleCheck::kBadValue);
  bad = e;
  bad.kind = static_cast<EventKind>(9);
  EXPECT_EQ(checkEvent(bad, p), SampleCheck::kBadValue);
  bad = e;
  bad.end_time = 3.0;
  EXPECT_EQ(checkEvent(bad, p), SampleCheck::kBadTime);
  bad = e;
  bad.detail.assign(p.max_text + 1, 'x');
  EXPECT_EQ(checkEvent(bad, p), SampleCheck::kOversized);
}

TEST(ValidationTest, ChecksCommands) {
  const ValidationParams p = params();
  Command c;
  c.kind = CommandKind::kFormationChange;
  c.sim_time = 2.0;
  c.formation.assign(4, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(checkCommand(c, p), SampleCheck::kOk);
  Command bad = c;
  bad.formation.resize(3);
  EXPECT_EQ(checkCommand(bad, p), SampleCheck::kBadSize);
  bad = c;
  bad.formation[1].x() = kNaN;
  EXPECT_EQ(checkCommand(bad, p), SampleCheck::kNonFinite);
  bad = c;
  bad.target = 9;
  EXPECT_EQ(checkCommand(bad, p), SampleCheck::kBadValue);
  Command fault;
  fault.kind = CommandKind::kFault;
  fault.target = 2;
  fault.fault.kind = FaultKind::kDrift;
  fault.fault.drift_velocity_mps = Eigen::Vector3d(0.5, 0, 0);
  EXPECT_EQ(checkCommand(fault, p), SampleCheck::kOk);
  Command odd = fault;
  odd.fault.kind = FaultKind::kNone;
  EXPECT_EQ(checkCommand(odd, p), SampleCheck::kBadValue);
  odd.fault.kind = static_cast<FaultKind>(kMaxFaultKind + 1);
  EXPECT_EQ(checkCommand(odd, p), SampleCheck::kBadValue);
  odd = fault;
  odd.fault.duration_s = -1.0;
  EXPECT_EQ(checkCommand(odd, p), SampleCheck::kBadValue);
  odd = fault;
  odd.fault.wander_radius_m = -2.0;
  EXPECT_EQ(checkCommand(odd, p), SampleCheck::kBadValue);
  odd = fault;
  odd.fault.drift_velocity_mps.y() = kNaN;
  EXPECT_EQ(checkCommand(odd, p), SampleCheck::kNonFinite);
  odd = fault;
  odd.fault.wander_speed_mps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkCommand(odd, p), SampleCheck::kNonFinite);
}

TEST(ValidationTest, EveryFaultKindHasANameThatParsesBack) {
  for (uint8_t k = 0; k <= kMaxFaultKind; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    EXPECT_EQ(faultKindFromString(toString(kind)), kind) << toString(kind);
  }
  EXPECT_EQ(faultKindFromString("wrong_trajectory"), std::nullopt);
  EXPECT_STREQ(toString(static_cast<FaultKind>(kMaxFaultKind + 1)), "unknown");
}

TEST(ValidationTest, RejectionCountsSumOverReasons) {
  RejectionCounts a;
  a.accepted = 3;
  a.by_reason[static_cast<size_t>(SampleCheck::kNonFinite)] = 2;
  RejectionCounts b;
  b.by_reason[static_cast<size_t>(SampleCheck::kStaleSequence)] = 5;
  b.by_reason[static_cast<size_t>(SampleCheck::kRepeat)] = 4;  // dropped, but no rejection
  a += b;
  EXPECT_EQ(a.accepted, 3u);
  EXPECT_EQ(a.rejected(), 7u);
  EXPECT_EQ(a.repeats(), 4u);
  EXPECT_EQ(a.of(SampleCheck::kStaleSequence), 5u);
  EXPECT_STREQ(toString(SampleCheck::kStaleSequence), "stale_sequence");
}

TEST(SourceArbiterTest, TheFirstWriterKeepsTheKeyUntilItFallsSilent) {
  constexpr int64_t kS = 1'000'000'000;
  SourceArbiter arbiter(10 * kS);
  EXPECT_EQ(arbiter.admit(0, 111, 0), SampleCheck::kOk);
  EXPECT_EQ(arbiter.admit(0, 222, 1 * kS), SampleCheck::kContested);  // the current one is alive
  EXPECT_EQ(arbiter.admit(1, 222, 1 * kS), SampleCheck::kOk);         // keys are independent
  EXPECT_EQ(arbiter.admit(0, 111, 5 * kS), SampleCheck::kOk);
  EXPECT_EQ(arbiter.admit(0, 222, 14 * kS), SampleCheck::kContested);  // 9 s of silence: not yet
  EXPECT_EQ(arbiter.takeovers(), 0u);
  EXPECT_EQ(arbiter.admit(0, 222, 15 * kS), SampleCheck::kOk);  // 10 s: a restart takes over
  EXPECT_EQ(arbiter.takeovers(), 1u);
  EXPECT_EQ(arbiter.admit(0, 111, 16 * kS), SampleCheck::kContested);  // the old one lost it
  EXPECT_EQ(arbiter.admit(0, 222, 16 * kS), SampleCheck::kOk);
  EXPECT_STREQ(toString(SampleCheck::kContested), "contested");
}

}  // namespace
}  // namespace flip::protocol
