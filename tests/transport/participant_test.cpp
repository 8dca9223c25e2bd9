// Loopback DDS tests of the participant: every message type round-trips between two real
// participants, discovery is counted, domains are isolated, and bad configurations are refused.
#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <algorithm>
#include <random>

#include "flip_test/dds_test_support.hpp"

namespace flip::transport {

void PrintTo(EndpointDiscovery discovery, std::ostream* out) { *out << toString(discovery); }

namespace {

using testing::config;
using testing::make;
using testing::testDomain;
using testing::waitUntil;

protocol::AgentTrajectory sampleTrajectory(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const int pieces = 4;
  Eigen::VectorXd durations(pieces);
  for (int i = 0; i < pieces; ++i) {
    durations(i) = 0.3 + 0.1 * i;
  }
  planning::Coefficients c(6 * pieces, 3);
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    c.data()[i] = u(rng);
  }
  protocol::AgentTrajectory t;
  t.agent_id = 0;
  t.seq = 1;
  t.stamp = 2.5;
  t.trajectory = planning::Trajectory(2.75, durations, c);
  t.planner = protocol::PlannerStats{3, 42, 12.5, 1.25, 7, 9};
  return t;
}

// Publishes `sample` every 50 ms (best-effort topics may lose the first) until one arrives.
template <typename T, typename Bump>
std::vector<T> exchange(Writer<T>& writer, Reader<T>& reader, T sample, Bump bump) {
  std::vector<T> got;
  for (int attempt = 0; attempt < 100 && got.empty(); ++attempt) {
    EXPECT_TRUE(writer.publish(sample).ok());
    reader.wait(std::chrono::milliseconds(50));
    reader.take(got);
    bump(sample);
  }
  return got;
}

// Every round trip runs with both endpoint discovery protocols (SEDP and the static catalogue).
class ParticipantTest : public ::testing::TestWithParam<EndpointDiscovery> {
 protected:
  void SetUp() override {
    // No agent count: a participant that does not know the run's layout checks no roles, so one
    // sender can round-trip every type.
    ParticipantConfig ca = config(testDomain(), 0, 2, 0);
    ParticipantConfig cb = config(testDomain(), 1, 2, 0);
    ca.endpoint_discovery = cb.endpoint_discovery = GetParam();
    a_ = make(ca);
    b_ = make(cb);
    ASSERT_TRUE(a_ && b_);
  }
  template <typename T>
  std::pair<std::unique_ptr<Writer<T>>, std::unique_ptr<Reader<T>>> pair() {
    auto w = a_->createWriter<T>();
    auto r = b_->createReader<T>();
    EXPECT_TRUE(w.ok() && r.ok());
    if (!w.ok() || !r.ok()) {
      return {};
    }
    auto writer = std::move(w).value();
    auto reader = std::move(r).value();
    EXPECT_TRUE(
        waitUntil([&] { return writer->matchedReaders() == 1 && reader->matchedWriters() == 1; }));
    return {std::move(writer), std::move(reader)};
  }
  std::unique_ptr<Participant> a_;
  std::unique_ptr<Participant> b_;
};

TEST_P(ParticipantTest, RoundTripsATrajectoryExactly) {
  auto [writer, reader] = pair<protocol::AgentTrajectory>();
  ASSERT_TRUE(writer && reader);
  std::mt19937_64 rng = flip_test::seededRng(17);
  const protocol::AgentTrajectory sent = sampleTrajectory(rng);
  const auto got = exchange(*writer, *reader, sent, [](protocol::AgentTrajectory& t) { ++t.seq; });
  ASSERT_EQ(got.size(), 1u);
  const protocol::AgentTrajectory& r = got[0];
  EXPECT_EQ(r.agent_id, 0u);
  EXPECT_EQ(r.stamp, sent.stamp);
  EXPECT_GT(r.wall_stamp_ns, 0);
  EXPECT_EQ(r.trajectory.startTime(), sent.trajectory.startTime());
  EXPECT_EQ(r.trajectory.durations(), sent.trajectory.durations());
  EXPECT_EQ(r.trajectory.coeffs(), sent.trajectory.coeffs());
  EXPECT_EQ(r.trajectory.positionAt(3.3), sent.trajectory.positionAt(3.3));
  EXPECT_EQ(r.planner.iterations, 42u);
  EXPECT_EQ(r.planner.ofps_time_ms, 1.25);
  EXPECT_EQ(r.planner.neighbours, 9u);
  EXPECT_GT(r.network.datagrams_received, 0u);  // the sender's own counters ride along
}

TEST_P(ParticipantTest, RoundTripsClockAndGroundTruth) {
  auto [clock_w, clock_r] = pair<protocol::ClockTick>();
  ASSERT_TRUE(clock_w && clock_r);
  protocol::ClockTick tick{12.5, 1250, 0.01, 0.5, true, true, 0};
  const auto ticks = exchange(*clock_w, *clock_r, tick, [](protocol::ClockTick& t) { ++t.tick; });
  ASSERT_EQ(ticks.size(), 1u);
  EXPECT_EQ(ticks[0].sim_time, 12.5);
  EXPECT_EQ(ticks[0].step, 0.01);
  EXPECT_EQ(ticks[0].rate, 0.5);
  EXPECT_TRUE(ticks[0].running && ticks[0].lockstep);

  auto [gt_w, gt_r] = pair<protocol::GroundTruth>();
  ASSERT_TRUE(gt_w && gt_r);
  protocol::GroundTruth gt;
  gt.sim_time = 3.0;
  gt.tick = 300;
  gt.agents.push_back(
      {0, {1, 2, 3}, {0.1, 0.2, 0.3}, protocol::kAgentAbnormal | protocol::kAgentColliding});
  const auto truths = exchange(*gt_w, *gt_r, gt, [](protocol::GroundTruth& g) { ++g.tick; });
  ASSERT_EQ(truths.size(), 1u);
  ASSERT_EQ(truths[0].agents.size(), 1u);
  EXPECT_EQ(truths[0].agents[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(truths[0].agents[0].velocity, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(truths[0].agents[0].abnormal());
  EXPECT_EQ(truths[0].agents[0].flags, protocol::kAgentAbnormal | protocol::kAgentColliding);
}

TEST_P(ParticipantTest, RoundTripsMapEventsAndCommands) {
  auto [map_w, map_r] = pair<protocol::ObstacleMap>();
  ASSERT_TRUE(map_w && map_r);
  protocol::ObstacleMap map;
  map.seed = 99;
  map.resolution = 0.2;
  map.bounds_min = {-5, -5, 0};
  map.bounds_max = {40, 5, 6};
  map.source = "generated:forest";
  map.octomap_binary.resize(300000);  // several UDP fragments
  std::mt19937_64 rng = flip_test::seededRng(3);
  for (uint8_t& byte : map.octomap_binary) {
    byte = static_cast<uint8_t>(rng());
  }
  const auto maps = exchange(*map_w, *map_r, map, [](protocol::ObstacleMap& m) { ++m.version; });
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].octomap_binary, map.octomap_binary);
  EXPECT_EQ(maps[0].bounds_max, map.bounds_max);
  EXPECT_EQ(maps[0].source, map.source);
  EXPECT_EQ(maps[0].seed, 99u);

  auto [ev_w, ev_r] = pair<protocol::Event>();
  ASSERT_TRUE(ev_w && ev_r);
  protocol::Event ev;
  ev.kind = protocol::EventKind::kFaultStart;
  ev.sim_time = 5.0;
  ev.end_time = 5.0;
  ev.fault = protocol::FaultKind::kDrift;
  ev.position = {1, 1, 2};
  ev.detail = "drift 0.5 m/s";
  const auto events = exchange(*ev_w, *ev_r, ev, [](protocol::Event& e) { ++e.seq; });
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, protocol::EventKind::kFaultStart);
  EXPECT_EQ(events[0].fault, protocol::FaultKind::kDrift);
  EXPECT_EQ(events[0].detail, ev.detail);

  auto [cmd_w, cmd_r] = pair<protocol::Command>();
  ASSERT_TRUE(cmd_w && cmd_r);
  protocol::Command cmd;
  cmd.kind = protocol::CommandKind::kFormationChange;
  cmd.sim_time = 8.0;
  cmd.formation = {{1, 0, 0}};
  const auto commands = exchange(*cmd_w, *cmd_r, cmd, [](protocol::Command& c) { ++c.seq; });
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0].kind, protocol::CommandKind::kFormationChange);
  ASSERT_EQ(commands[0].formation.size(), 1u);
  EXPECT_EQ(commands[0].formation[0], Eigen::Vector3d(1, 0, 0));
}

TEST_P(ParticipantTest, AFaultCommandKeepsEveryTypedField) {
  auto [w, r] = pair<protocol::Command>();
  ASSERT_TRUE(w && r);
  protocol::Command cmd;
  cmd.kind = protocol::CommandKind::kFault;
  cmd.sim_time = 6.5;
  cmd.target = 0;
  cmd.fault.kind = protocol::FaultKind::kWander;
  cmd.fault.duration_s = 4.25;
  cmd.fault.drift_velocity_mps = Eigen::Vector3d(0.1, -0.2, 0.3);
  cmd.fault.wander_speed_mps = 0.7;
  cmd.fault.wander_radius_m = 2.5;
  cmd.fault.wander_seed = 0xFEDCBA9876543210ull;
  const auto got = exchange(*w, *r, cmd, [](protocol::Command& c) { ++c.seq; });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].fault, cmd.fault);
}

TEST_P(ParticipantTest, CountsDiscoveredParticipants) {
  EXPECT_TRUE(waitUntil(
      [&] { return a_->discoveredParticipants() == 1 && b_->discoveredParticipants() == 1; }));
  EXPECT_EQ(a_->discoveredIndices(), std::vector<uint32_t>{1});
  EXPECT_EQ(b_->discoveredIndices(), std::vector<uint32_t>{0});
  b_.reset();
  EXPECT_TRUE(waitUntil([&] { return a_->discoveredParticipants() == 0; }));
}

INSTANTIATE_TEST_SUITE_P(EndpointDiscovery, ParticipantTest,
                         ::testing::Values(EndpointDiscovery::kSimple, EndpointDiscovery::kStatic),
                         [](const auto& param_info) {
                           return std::string(toString(param_info.param));
                         });

// Static EDP matches only participants that use the catalogue: a simple and a static participant
// see each other (SPDP) but never match endpoints. This is why a run uses one protocol throughout.
TEST(EndpointDiscoveryTest, SimpleAndStaticParticipantsDiscoverEachOtherButNeverMatch) {
  ParticipantConfig cs = config(testDomain(), 1, 2, 1);  // the world (it publishes the clock)
  ParticipantConfig cst = config(testDomain(), 0, 2, 1);
  cst.endpoint_discovery = EndpointDiscovery::kStatic;
  auto simple = make(cs);
  auto fixed = make(cst);
  ASSERT_TRUE(simple && fixed);
  EXPECT_EQ(fixed->config().endpoint_discovery, EndpointDiscovery::kStatic);
  auto w = simple->createWriter<protocol::ClockTick>();
  auto r = fixed->createReader<protocol::ClockTick>();
  ASSERT_TRUE(w.ok() && r.ok());
  EXPECT_TRUE(waitUntil([&] {
    return simple->discoveredParticipants() == 1 && fixed->discoveredParticipants() == 1;
  }));
  EXPECT_FALSE(waitUntil([&] { return (*w)->matchedReaders() > 0 || (*r)->matchedWriters() > 0; },
                         std::chrono::milliseconds(1500)));
}

// Endpoints created after the participants found each other are matched too: under static EDP
// each new endpoint changes the announcement, and the peer reads the new entry from it.
TEST(EndpointDiscoveryTest, StaticDiscoveryMatchesEndpointsCreatedLater) {
  const uint32_t domain = testDomain();
  std::vector<std::unique_ptr<Participant>> ps;
  for (uint32_t i = 0; i < 3; ++i) {
    ParticipantConfig c = config(domain, i, 3, 2);
    c.endpoint_discovery = EndpointDiscovery::kStatic;
    ps.push_back(make(c));
    ASSERT_TRUE(ps.back());
  }
  ASSERT_TRUE(waitUntil([&] {
    return std::all_of(ps.begin(), ps.end(),
                       [](const auto& p) { return p->discoveredParticipants() == 2; });
  }));
  auto w0 = ps[0]->createWriter<protocol::AgentTrajectory>();
  auto w1 = ps[1]->createWriter<protocol::AgentTrajectory>();
  auto r2 = ps[2]->createReader<protocol::AgentTrajectory>();
  auto map_w = ps[2]->createWriter<protocol::ObstacleMap>();
  ASSERT_TRUE(w0.ok() && w1.ok() && r2.ok() && map_w.ok());
  EXPECT_TRUE(waitUntil([&] {
    return (*w0)->matchedReaders() == 1 && (*w1)->matchedReaders() == 1 &&
           (*r2)->matchedWriters() == 2;
  }));
  // A transient-local map published before its reader exists reaches the late reader.
  protocol::ObstacleMap map;
  map.version = 1;
  map.resolution = 0.2;
  map.bounds_min = {0, 0, 0};
  map.bounds_max = {1, 1, 1};
  map.source = "generated:forest";
  map.octomap_binary.assign(1000, 7);
  ASSERT_TRUE((*map_w)->publish(map).ok());
  auto map_r = ps[0]->createReader<protocol::ObstacleMap>();
  ASSERT_TRUE(map_r.ok());
  std::vector<protocol::ObstacleMap> got;
  EXPECT_TRUE(waitUntil([&] {
    (*map_r)->take(got);
    return !got.empty();
  }));
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got[0].octomap_binary, map.octomap_binary);
}

TEST(ParticipantIsolationTest, DifferentDomainsDoNotSeeEachOther) {
  const uint32_t d = testDomain(31);
  // One process cannot hold two participants with the same id, even in different domains.
  auto a = make(config(d, 1, 3, 1));  // the world's index: the clock is the world's
  auto same = make(config(d, 0, 3, 1));
  auto other = make(config(testDomain(32), 2, 3, 1));
  ASSERT_TRUE(a && same && other);
  auto writer = std::move(a->createWriter<protocol::ClockTick>()).value();
  auto reader_same = std::move(same->createReader<protocol::ClockTick>()).value();
  auto reader_other = std::move(other->createReader<protocol::ClockTick>()).value();
  EXPECT_TRUE(waitUntil([&] { return writer->matchedReaders() == 1; }));
  std::vector<protocol::ClockTick> got_same;
  std::vector<protocol::ClockTick> got_other;
  for (uint64_t tick = 0; tick < 40; ++tick) {
    ASSERT_TRUE(
        writer->publish(protocol::ClockTick{0.01 * tick, tick, 0.01, 1.0, true, false, 0}).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    reader_same->take(got_same);
    reader_other->take(got_other);
  }
  EXPECT_GT(got_same.size(), 30u);
  EXPECT_TRUE(got_other.empty());
  EXPECT_EQ(other->discoveredParticipants(), 0u);
  EXPECT_EQ(writer->matchedReaders(), 1u);
}

TEST(ParticipantIsolationTest, AFullDomainStaysInsideItsPortRange) {
  const uint32_t d = testDomain(47, 2 * 245);  // d and d + 1 locked
  // 245 participants fit 500 ports per domain; the top index binds just below domain d+1's base.
  auto top = make(config(d, 244, 245, 0));
  auto next = make(config(d + 1, 0, 2, 0));
  EXPECT_TRUE(top && next);
  Result<std::unique_ptr<Participant>> too_many = Participant::create(config(d, 0, 246, 0));
  ASSERT_FALSE(too_many.ok());
  EXPECT_NE(too_many.error().message.find("domainIDGain"), std::string::npos)
      << too_many.error().message;
}

TEST(ParticipantHostsTest, PortsFollowTheSlotOnTheHostAndPeersOnOneHostStillMatch) {
  // 4 agents on two hosts: agents 0, 1, the world (4), the recorder (5) and the tool (6) on the
  // first (slots 0, 1, 2, 3, 4), agents 2 and 3 on the second (slots 0, 1), unreachable here.
  const uint32_t d = testDomain(33);
  ParticipantConfig agent = config(d, 0, 7, 4);
  agent.hosts = {"127.0.0.1", "10.255.255.254"};
  ParticipantConfig world = agent;
  world.participant_index = 4;
  auto a = make(agent);
  auto w = make(world);
  ASSERT_TRUE(a && w);
  EXPECT_EQ(a->portsOf(2).metatraffic, a->portsOf(0).metatraffic);      // slot 0 on each host
  EXPECT_EQ(a->portsOf(4).metatraffic, a->portsOf(0).metatraffic + 4);  // slot 2, gain 2
  EXPECT_EQ(a->portsOf(6).user_data, a->portsOf(0).user_data + 8);      // slot 4
  auto writer = std::move(w->createWriter<protocol::ClockTick>()).value();
  auto reader = std::move(a->createReader<protocol::ClockTick>()).value();
  EXPECT_TRUE(waitUntil([&] { return writer->matchedReaders() == 1; }));
  EXPECT_EQ(a->discoveredIndices(), (std::vector<uint32_t>{4}));
}

TEST(ParticipantConfigTest, RefusesInvalidConfigurationsWithTheField) {
  auto expectError = [](const ParticipantConfig& c, const std::string& field) {
    Result<std::unique_ptr<Participant>> p = Participant::create(c);
    ASSERT_FALSE(p.ok()) << field;
    EXPECT_EQ(p.error().message.rfind(field, 0), 0u) << p.error().message;
  };
  ParticipantConfig c = config(testDomain(), 3, 3, 0);
  expectError(c, "participant_index");
  c = config(testDomain(), 0, 3, 4);
  expectError(c, "agent_count");
  c = config(testDomain(), 0, 3, 0);
  c.hosts = {"localhost"};
  expectError(c, "hosts");
  c = config(testDomain(), 0, 3, 0);
  c.emulation.defaults.loss = 2.0;
  expectError(c, "emulation.defaults.loss");
  c = config(200, 0, 3, 0);  // past port 65535: Fast DDS itself would exit()
  expectError(c, "domain_id");
  c = config(testDomain(), 0, 3, 0);
  c.participant_profile = "no_such_profile";
  expectError(c, "participant_profile");
}

}  // namespace
}  // namespace flip::transport
