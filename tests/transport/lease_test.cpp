// Loopback DDS test of what the announcement gate's data refresh relies on: Fast DDS 2.9 renews a
// participant's lease on every RTPS message from it, so a peer that user data flows to needs no
// periodic announcement to stay alive. Short lease (4 s, announcements every 0.5 s) so the test
// sees several leases pass with the announcements thinned to one per 5 s; and when the data stops,
// the announcements come back within half a data refresh plus a period (3 s), inside the lease.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "flip_test/dds_test_support.hpp"

namespace flip::transport {
namespace {

using namespace std::chrono_literals;
using testing::config;
using testing::make;
using testing::testDomain;
using testing::waitUntil;

// The shipped participant's transport with a 4 s lease and 0.5 s announcements.
constexpr const char* kShortLeaseProfile = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lease_test_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="flip_test_short_lease">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>lease_test_udp</transport_id></userTransports>
        <port><domainIDGain>500</domainIDGain></port>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <use_WriterLivelinessProtocol>false</use_WriterLivelinessProtocol>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";

protocol::AgentTrajectory hover(uint32_t agent, uint64_t seq) {
  protocol::AgentTrajectory t;
  t.agent_id = agent;
  t.seq = seq;
  t.stamp = 0.1 * static_cast<double>(seq);
  Eigen::VectorXd durations = Eigen::VectorXd::Constant(2, 0.5);
  planning::Coefficients c = planning::Coefficients::Zero(12, 3);
  c(0, 0) = c(6, 0) = static_cast<double>(agent);  // the constant terms: x = agent
  t.trajectory = planning::Trajectory(t.stamp, durations, c);
  return t;
}

TEST(LeaseTest, DataAloneKeepsPeersAliveWhileAnnouncementsAreThinned) {
  const std::filesystem::path profile = std::filesystem::temp_directory_path() /
                                        ("flip_lease_test_" + std::to_string(getpid()) + ".xml");
  std::ofstream(profile) << kShortLeaseProfile;
  const uint32_t domain = testDomain();
  std::unique_ptr<Participant> p[2];
  std::unique_ptr<Writer<protocol::AgentTrajectory>> w[2];
  std::unique_ptr<Reader<protocol::AgentTrajectory>> r[2];
  for (uint32_t i = 0; i < 2; ++i) {
    ParticipantConfig c = config(domain, i, 2, 2);
    c.endpoint_discovery = EndpointDiscovery::kStatic;
    c.profile_file = profile.string();
    c.participant_profile = "flip_test_short_lease";
    c.gates.announcement_min_interval = 300ms;
    c.gates.announcement_data_refresh = 5000ms;
    p[i] = make(c);
    ASSERT_TRUE(p[i]);
  }
  for (uint32_t i = 0; i < 2; ++i) {
    auto writer = p[i]->createWriter<protocol::AgentTrajectory>();
    auto reader = p[i]->createReader<protocol::AgentTrajectory>();
    ASSERT_TRUE(writer.ok() && reader.ok());
    w[i] = std::move(writer).value();
    r[i] = std::move(reader).value();
  }
  ASSERT_TRUE(
      waitUntil([&] { return w[0]->matchedReaders() == 1 && w[1]->matchedReaders() == 1; }));
  std::filesystem::remove(profile);

  // Both publish at 5 Hz for 20 s (5 s at the usual rules, then 15 s, almost 4 leases, thinned);
  // then participant 0 falls silent and its announcements must come back before its lease ends.
  uint64_t seq = 0;
  int lost = 0;
  uint64_t received[2] = {0, 0};
  std::vector<protocol::AgentTrajectory> got;
  const auto start = std::chrono::steady_clock::now();
  const auto silent_from = start + 20s;
  const auto end = start + 28s;
  while (std::chrono::steady_clock::now() < end) {
    ++seq;
    const bool both = std::chrono::steady_clock::now() < silent_from;
    for (uint32_t i = 0; i < 2; ++i) {
      if (i == 1 || both) ASSERT_TRUE(w[i]->publish(hover(i, seq)).ok());
    }
    std::this_thread::sleep_for(200ms);
    for (uint32_t i = 0; i < 2; ++i) {
      r[i]->take(got);
      received[i] += got.size();
      got.clear();
      if (p[i]->discoveredParticipants() != 1 || w[i]->matchedReaders() != 1) ++lost;
    }
  }
  EXPECT_EQ(lost, 0) << "a participant lost its peer (lease expired)";
  EXPECT_GE(received[0], 120u);  // 28 s of participant 1's samples, a few lost
  EXPECT_GE(received[1], 90u);   // 20 s of participant 0's
  // 15 s of announcements every 0.5 s thinned to one per 5 s, on each side.
  for (uint32_t i = 0; i < 2; ++i) {
    EXPECT_GE(p[i]->networkCounters().announcements_suppressed, 20u) << "participant " << i;
  }
}

}  // namespace
}  // namespace flip::transport
