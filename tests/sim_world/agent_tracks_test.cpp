// Ground truth per agent: committed-trajectory sampling, the prediction rule, liveness, crashes,
// rejected samples and seeded tracking noise.
#include "flip/sim_world/agent_tracks.hpp"

#include "world_test_support.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <cmath>
#include <random>

namespace flip::sim_world {
namespace {

using testing::hover;
using testing::line;
using testing::randomTrajectory;
using testing::sample;

std::vector<Eigen::Vector3d> starts(int n) {
  std::vector<Eigen::Vector3d> s;
  for (int i = 0; i < n; ++i) {
    s.emplace_back(2.0 * i, 0.0, 1.0);
  }
  return s;
}

TEST(AgentTracksTest, AgentsStandAtTheirStartBeforeAnyTrajectory) {
  AgentTracks tracks(starts(3), TrackParams{});
  std::vector<protocol::AgentState> out;
  tracks.sample(4.0, out);
  ASSERT_EQ(out.size(), 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out[i].id, i);
    EXPECT_TRUE(out[i].position.isApprox(starts(3)[i]));
    EXPECT_TRUE(out[i].velocity.isZero());
  }
}

TEST(AgentTracksTest, GroundTruthIsTheTrajectorySampledAtSimTime) {
  std::mt19937_64 rng = flip_test::seededRng(11);
  AgentTracks tracks(starts(2), TrackParams{});
  const planning::Trajectory t = randomTrajectory(rng, Eigen::Vector3d(1, 2, 3), 0.5, 4);
  ASSERT_EQ(tracks.update(sample(1, 1, 0.5, t), 0.5), TrackUpdate::kAccepted);
  std::vector<protocol::AgentState> out;
  std::uniform_real_distribution<double> when(0.5, t.endTime());
  for (int k = 0; k < 50; ++k) {
    const double now = when(rng);
    tracks.sample(now, out);
    EXPECT_TRUE(out[1].position.isApprox(t.positionAt(now), 1e-12)) << now;
    EXPECT_TRUE(out[1].velocity.isApprox(t.velocityAt(now), 1e-12)) << now;
  }
}

TEST(AgentTracksTest, PastTheEndAnAgentHoldsWhereItsTrajectoryLeftItAtRest) {
  AgentTracks tracks(starts(1), TrackParams{});
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  ASSERT_EQ(tracks.update(sample(0, 1, 0.0, line(Eigen::Vector3d::Zero(), v, 0.0, 2.0)), 0.0),
            TrackUpdate::kAccepted);
  std::vector<protocol::AgentState> out;
  tracks.sample(2.25, out);
  EXPECT_NEAR(out[0].position.x(), 2.0, 1e-12);  // the planners' predictPosition: the same hold
  EXPECT_TRUE(out[0].velocity.isZero());
  tracks.sample(5.0, out);
  EXPECT_NEAR(out[0].position.x(), 2.0, 1e-12);
  EXPECT_TRUE(out[0].velocity.isZero());
}

TEST(AgentTracksTest, APlanThatStartsLaterWaitsWhileTheCommittedOneIsFlown) {
  AgentTracks tracks(starts(1), TrackParams{});
  const planning::Trajectory committed =
      line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 0.0, 5.0);
  const planning::Trajectory next = hover(Eigen::Vector3d(1.1, 0.5, 0.0), 1.1, 5.0);
  ASSERT_EQ(tracks.update(sample(0, 1, 0.0, committed), 0.0), TrackUpdate::kAccepted);
  ASSERT_EQ(tracks.update(sample(0, 2, 1.0, next), 1.02), TrackUpdate::kAccepted);
  std::vector<protocol::AgentState> out;
  tracks.sample(1.05, out);
  EXPECT_NEAR(out[0].position.x(), 1.05, 1e-12);  // still the committed one
  tracks.sample(1.1, out);
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(1.1, 0.5, 0.0)));
  EXPECT_EQ(tracks.track(0).stamp, 1.0);
}

TEST(AgentTracksTest, StaleInvalidAndUnknownSamplesAreDroppedAndCounted) {
  AgentTracks tracks(starts(2), TrackParams{});
  const planning::Trajectory good = hover(Eigen::Vector3d::Ones(), 0.0, 2.0);
  EXPECT_EQ(tracks.update(sample(0, 5, 0.0, good), 0.0), TrackUpdate::kAccepted);
  EXPECT_EQ(tracks.update(sample(0, 5, 0.0, good), 0.0), TrackUpdate::kStale);
  EXPECT_EQ(tracks.update(sample(0, 4, 0.0, good), 0.0), TrackUpdate::kStale);
  EXPECT_EQ(tracks.update(sample(2, 1, 0.0, good), 0.0), TrackUpdate::kUnknownAgent);
  planning::Coefficients c = planning::Coefficients::Zero(6, 3);
  c(0, 0) = std::nan("");
  EXPECT_EQ(
      tracks.update(sample(1, 1, 0.0, planning::Trajectory(0.0, Eigen::VectorXd::Ones(1), c)), 0.0),
      TrackUpdate::kInvalid);
  EXPECT_EQ(tracks.update(sample(1, 1, 0.0, planning::Trajectory()), 0.0), TrackUpdate::kInvalid);
  EXPECT_EQ(tracks.counters().accepted, 1u);
  EXPECT_EQ(tracks.counters().stale, 2u);
  EXPECT_EQ(tracks.counters().unknown_agent, 1u);
  EXPECT_EQ(tracks.counters().invalid, 2u);
  EXPECT_EQ(tracks.counters().dropped(), 5u);
  EXPECT_FALSE(tracks.track(1).heard);
}

TEST(AgentTracksTest, ANewSourceStartsItsSequenceAfresh) {
  AgentTracks tracks(starts(1), TrackParams{});
  const planning::Trajectory good = hover(Eigen::Vector3d::Ones(), 0.0, 2.0);
  const planning::Trajectory moved = hover(Eigen::Vector3d(3, 0, 1), 0.0, 2.0);
  EXPECT_EQ(tracks.update(sample(0, 50, 0.0, good), 0.0, 7), TrackUpdate::kAccepted);
  EXPECT_EQ(tracks.update(sample(0, 50, 0.0, good), 0.0, 7), TrackUpdate::kStale);
  // A restarted agent process (another incarnation) numbers its trajectories from 1 again.
  EXPECT_EQ(tracks.update(sample(0, 1, 0.0, moved), 0.0, 8), TrackUpdate::kAccepted);
  EXPECT_EQ(tracks.track(0).source, 8u);
  EXPECT_EQ(tracks.update(sample(0, 1, 0.0, moved), 0.0, 8), TrackUpdate::kStale);
  std::vector<protocol::AgentState> out;
  tracks.sample(1.0, out);
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(3, 0, 1)));
}

TEST(AgentTracksTest, AgentsComeUpWhenHeardAndGoDownAfterThreeSilentSeconds) {
  TrackParams params;
  params.down_after_s = 3.0;
  AgentTracks tracks(starts(2), params);
  std::vector<protocol::Event> events;
  tracks.updateLiveness(0.0, false, events);
  EXPECT_TRUE(events.empty());
  ASSERT_EQ(tracks.update(sample(0, 1, 0.0, hover(Eigen::Vector3d::Zero(), 0.0, 10.0)), 0.0),
            TrackUpdate::kAccepted);
  tracks.updateLiveness(0.0, false, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kAgentUp);
  EXPECT_EQ(events[0].agent_id, 0u);
  events.clear();
  tracks.updateLiveness(2.9, true, events);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(tracks.upCount(), 1u);
  tracks.updateLiveness(3.0, true, events);  // agent 0 silent for 3 s; agent 1 never heard
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kAgentDown);
  EXPECT_EQ(events[1].kind, protocol::EventKind::kAgentDown);
  EXPECT_EQ(events[1].detail, "never heard");
  std::vector<protocol::AgentState> out;
  tracks.sample(3.0, out);
  EXPECT_EQ(out[0].flags, protocol::kAgentDown);
  events.clear();
  ASSERT_EQ(tracks.update(sample(0, 2, 3.5, hover(Eigen::Vector3d::Zero(), 3.5, 10.0)), 3.5),
            TrackUpdate::kAccepted);
  tracks.updateLiveness(3.52, true, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kAgentUp);
  tracks.sample(3.52, out);
  EXPECT_EQ(out[0].flags, 0);
}

TEST(AgentTracksTest, ACrashedAgentHoldsWhereItWasAndIgnoresTrajectories) {
  AgentTracks tracks(starts(1), TrackParams{});
  ASSERT_EQ(tracks.update(sample(0, 1, 0.0,
                                 line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0), 0.0, 9.0)),
                          0.0),
            TrackUpdate::kAccepted);
  tracks.crash(0, 2.0);
  std::vector<protocol::Event> events;
  tracks.updateLiveness(2.0, true, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kAgentDown);
  EXPECT_EQ(events[0].detail, "crashed");
  EXPECT_EQ(tracks.update(sample(0, 2, 2.1, hover(Eigen::Vector3d(9, 9, 9), 2.1, 5.0)), 2.1),
            TrackUpdate::kIgnoredCrashed);
  std::vector<protocol::AgentState> out;
  tracks.sample(6.0, out);
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(0.0, 2.0, 0.0)));
  EXPECT_TRUE(out[0].velocity.isZero());
  EXPECT_EQ(out[0].flags, protocol::kAgentDown);
}

TEST(AgentTracksTest, AKilledAgentIsDownAndFliesItsLastTrajectoryUntilANewProcessSpeaks) {
  AgentTracks tracks(starts(1), TrackParams{});
  const planning::Trajectory flight =
      line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 0.0, 9.0);
  ASSERT_EQ(tracks.update(sample(0, 4, 0.0, flight), 0.0, 7), TrackUpdate::kAccepted);
  std::vector<protocol::Event> events;
  tracks.updateLiveness(1.0, true, events);
  events.clear();
  tracks.markKilled(0);
  tracks.updateLiveness(2.0, true, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kAgentDown);
  EXPECT_EQ(events[0].detail, "killed (scheduled)");
  // A last sample of the dying process still moves the body, but does not bring it back up.
  const planning::Trajectory last =
      line(Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 1, 0), 2.0, 5.0);
  EXPECT_EQ(tracks.update(sample(0, 5, 2.0, last), 2.05, 7), TrackUpdate::kAccepted);
  events.clear();
  tracks.updateLiveness(2.1, true, events);
  EXPECT_TRUE(events.empty());
  EXPECT_TRUE(tracks.track(0).absent);
  EXPECT_TRUE(tracks.inAirspace(0));  // a killed body still flies: it collides like any other
  std::vector<protocol::AgentState> out;
  tracks.sample(4.0, out);
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(2, 2, 0)));
  EXPECT_EQ(out[0].flags, protocol::kAgentDown);
  // The restarted process (another source) numbers from 1 and brings the agent back.
  EXPECT_EQ(tracks.update(sample(0, 1, 6.0, hover(Eigen::Vector3d(2, 3, 0), 6.0, 5.0)), 6.0, 9),
            TrackUpdate::kAccepted);
  EXPECT_FALSE(tracks.track(0).absent);
  EXPECT_EQ(tracks.counters().rejoined, 1u);
  tracks.updateLiveness(6.02, true, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kAgentUp);
}

TEST(AgentTracksTest, AKilledBodyThatHoversStopsAtTheKillUntilANewProcessSpeaks) {
  AgentTracks tracks(starts(1), TrackParams{});
  tracks.update(
      sample(0, 4, 0.0, line(Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)), 0.0,
      7);
  tracks.markKilled(0);
  tracks.hoverAt(0, 2.0);
  std::vector<protocol::AgentState> out;
  tracks.sample(5.0, out);
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(2, 0, 3)));  // not at x = 5
  EXPECT_TRUE(out[0].velocity.isZero());
  EXPECT_TRUE(tracks.inAirspace(0));
  tracks.update(sample(0, 1, 6.0, hover(Eigen::Vector3d(2, 0, 3.5), 6.0, 5.0)), 6.0, 9);
  tracks.sample(7.0, out);  // the new process flies it
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(2, 0, 3.5)));
}

TEST(AgentTracksTest, AKilledBodyThatFallsDropsToTheGroundAndLeavesTheAirspace) {
  TrackParams params;
  params.rest_z_m = 0.15;
  AgentTracks tracks(starts(1), params);
  tracks.update(
      sample(0, 4, 0.0, line(Eigen::Vector3d(0, 1, 5.05), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)), 0.0,
      7);
  tracks.markKilled(0);
  tracks.fallFrom(0, 2.0);
  std::vector<protocol::AgentState> out;
  tracks.sample(2.5, out);  // 0.5 s of free fall: 1.226 m down, at 4.905 m/s
  EXPECT_NEAR(out[0].position.z(), 5.05 - 0.5 * 9.81 * 0.25, 1e-12);
  EXPECT_NEAR(out[0].position.x(), 2.0, 1e-12);
  EXPECT_NEAR(out[0].velocity.z(), -4.905, 1e-12);
  EXPECT_TRUE(tracks.inAirspace(0));  // on its way down it can hit an agent
  EXPECT_TRUE(tracks.falling(0));
  tracks.sample(3.0, out);  // 4.9 m down at 1 s: on the ground (after 0.9995 s)
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(2, 1, 0.15)));
  EXPECT_TRUE(out[0].velocity.isZero());
  EXPECT_FALSE(tracks.inAirspace(0));
  tracks.sample(9.0, out);
  EXPECT_TRUE(out[0].position.isApprox(Eigen::Vector3d(2, 1, 0.15)));
}

TEST(AgentTracksTest, ALateJoinerIsDownAndOffTheAirspaceUntilItsFirstTrajectory) {
  AgentTracks tracks(starts(2), TrackParams{});
  tracks.markJoiningLate(1);
  std::vector<protocol::Event> events;
  tracks.updateLiveness(0.0, false, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].agent_id, 1u);
  EXPECT_EQ(events[0].detail, "joins late");
  EXPECT_FALSE(tracks.inAirspace(1));
  EXPECT_TRUE(tracks.inAirspace(0));
  std::vector<protocol::AgentState> out;
  tracks.sample(3.0, out);
  EXPECT_TRUE(out[1].position.isApprox(starts(2)[1]));
  EXPECT_EQ(out[1].flags, protocol::kAgentDown);
  EXPECT_EQ(tracks.update(sample(1, 1, 5.0, hover(starts(2)[1], 5.0, 5.0)), 5.0, 3),
            TrackUpdate::kAccepted);
  EXPECT_TRUE(tracks.inAirspace(1));
  EXPECT_FALSE(tracks.track(1).absent);
  events.clear();
  tracks.updateLiveness(5.0, true, events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, protocol::EventKind::kAgentUp);
}

TEST(AgentTracksTest, TrackingNoiseIsSeededAndHasTheRequestedSpread) {
  TrackParams params;
  params.tracking_noise_m = 0.05;
  params.seed = 99;
  AgentTracks a(starts(4), params);
  AgentTracks b(starts(4), params);
  params.seed = 100;
  AgentTracks c(starts(4), params);
  std::vector<protocol::AgentState> sa, sb, sc;
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  bool differs = false;
  for (int k = 0; k < 2500; ++k) {
    a.sample(0.02 * k, sa);
    b.sample(0.02 * k, sb);
    c.sample(0.02 * k, sc);
    for (size_t i = 0; i < sa.size(); ++i) {
      EXPECT_EQ(sa[i].position, sb[i].position);
      differs = differs || sa[i].position != sc[i].position;
      const Eigen::Vector3d e = sa[i].position - starts(4)[i];
      for (int d = 0; d < 3; ++d) {
        sum += e[d];
        sum2 += e[d] * e[d];
        ++n;
      }
    }
  }
  EXPECT_TRUE(differs);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(sd, 0.05, 0.0015);
}

TEST(AgentTracksTest, StandardNormalHasZeroMeanAndUnitVariance) {
  std::mt19937_64 rng = flip_test::seededRng(5);
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = standardNormal(rng);
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // the kurtosis of a normal
}

}  // namespace
}  // namespace flip::sim_world
