// Loopback DDS tests of the emulated network inside the transport: loss and latency on user
// data, the same drops for the same seed, impaired discovery, reliable repair, runtime changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>

#include "flip/transport/raw_trajectory.hpp"
#include "flip_test/dds_test_support.hpp"

namespace flip::transport {
namespace {

using testing::make;
using testing::testDomain;
using testing::waitUntil;

// A user profile (loaded before the built-in one, so it wins) that gives the trajectory reader a
// deep queue: the tests measure the emulator, not keep-last-1 overwrites when the test thread is
// descheduled on a loaded machine.
const std::string& deepReaderProfile() {
  struct Remover {
    std::string file;
    ~Remover() { std::remove(file.c_str()); }
  };
  static const Remover written{[] {
    std::string file =
        ::testing::TempDir() + "flip_deep_reader_" + std::to_string(getpid()) + ".xml";
    std::ofstream out(file);
    out << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_reader profile_name="flip_trajectory">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      <resourceLimitsQos><max_samples>4000</max_samples><max_instances>4</max_instances>
        <max_samples_per_instance>1000</max_samples_per_instance></resourceLimitsQos>
    </topic>
    <qos><reliability><kind>BEST_EFFORT</kind></reliability>
      <data_sharing><kind>OFF</kind></data_sharing></qos>
  </data_reader>
</profiles></dds>
)";
    return file;
  }()};
  return written.file;
}

ParticipantConfig config(uint32_t domain, uint32_t index, uint32_t count, uint32_t agents) {
  ParticipantConfig c = testing::config(domain, index, count, agents);
  c.profile_file = deepReaderProfile();
  return c;
}

RawTrajectory sample(uint32_t seq) {
  RawTrajectory t;
  t.seq = seq;
  t.stamp = 1.0;
  t.start_time = 1.0;
  t.durations = {1.0};
  t.coefficients.assign(18, 0.5);
  return t;
}

struct Link {
  std::unique_ptr<Participant> sender;
  std::unique_ptr<Participant> receiver;
  std::unique_ptr<Writer<RawTrajectory>> writer;
  std::unique_ptr<Reader<protocol::AgentTrajectory>> reader;
};

// Agent 0 sends trajectories to participant 1, whose transport applies `emulation`.
Link makeLink(uint32_t domain, const protocol::NetworkEmulation& emulation) {
  Link link;
  link.sender = make(config(domain, 0, 2, 1));
  ParticipantConfig rc = config(domain, 1, 2, 1);
  rc.emulation = emulation;
  link.receiver = make(rc);
  if (!link.sender || !link.receiver) {
    return link;
  }
  link.writer = std::move(link.sender->createWriter<RawTrajectory>()).value();
  link.reader = std::move(link.receiver->createReader<protocol::AgentTrajectory>()).value();
  return link;
}

bool matched(const Link& link) {
  return waitUntil(
      [&] { return link.writer->matchedReaders() == 1 && link.reader->matchedWriters() == 1; });
}

// Publishes n samples at least `gap` apart while taking; returns the sequence numbers that arrived.
std::set<uint32_t> stream(Link& link, uint32_t n, std::chrono::milliseconds gap,
                          std::vector<protocol::ReceiveInfo>* infos = nullptr,
                          std::vector<protocol::AgentTrajectory>* got = nullptr) {
  std::vector<protocol::AgentTrajectory> local;
  std::vector<protocol::AgentTrajectory>& out = got != nullptr ? *got : local;
  for (uint32_t seq = 1; seq <= n; ++seq) {
    EXPECT_TRUE(link.writer->publish(sample(seq)).ok());
    const auto next = std::chrono::steady_clock::now() + gap;
    while (std::chrono::steady_clock::now() < next) {
      link.reader->wait(next - std::chrono::steady_clock::now());
      link.reader->take(out, infos);
    }
  }
  const auto drain = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (std::chrono::steady_clock::now() < drain) {
    link.reader->wait(std::chrono::milliseconds(20));
    link.reader->take(out, infos);
  }
  std::set<uint32_t> seqs;
  for (const protocol::AgentTrajectory& t : out) {
    seqs.insert(t.seq);
  }
  return seqs;
}

// The samples a LinkModel with the receiver's parameters lets through: every sample is one
// user-data datagram from agent 0 to participant 1, so DDS must deliver exactly these.
std::set<uint32_t> predicted(const protocol::NetworkEmulation& e, uint32_t n) {
  protocol::LinkModel model(e.paramsFor(0, 1), e.seed, 0, 1, protocol::Channel::kUserData);
  std::set<uint32_t> pass;
  for (uint32_t seq = 1; seq <= n; ++seq) {
    if (!model.next().drop) {
      pass.insert(seq);
    }
  }
  return pass;
}

protocol::NetworkEmulation lossy(uint64_t seed, double loss) {
  protocol::NetworkEmulation e;
  e.enabled = true;
  e.seed = seed;
  e.defaults.loss = loss;
  e.impair_metatraffic = false;  // discovery is not the subject here
  return e;
}

TEST(EmulatedTransportTest, DropsAndDelaysUserDataAsConfigured) {
  protocol::NetworkEmulation e = lossy(3, 0.3);
  e.defaults.latency_mean_s = 0.040;
  e.defaults.latency_jitter_s = 0.002;
  Link link = makeLink(testDomain(17), e);
  ASSERT_TRUE(link.reader && matched(link));
  constexpr uint32_t kSent = 300;
  std::vector<protocol::ReceiveInfo> infos;
  std::vector<protocol::AgentTrajectory> got;
  const std::set<uint32_t> seqs = stream(link, kSent, std::chrono::milliseconds(10), &infos, &got);
  const double delivered = static_cast<double>(seqs.size()) / kSent;
  EXPECT_NEAR(delivered, 0.7, 0.1);  // 4 sigma of a binomial(300, 0.3)
  EXPECT_EQ(seqs, predicted(e, kSent));

  std::vector<double> latency_ms;
  for (size_t i = 0; i < got.size(); ++i) {
    latency_ms.push_back(static_cast<double>(infos[i].receive_wall_ns - got[i].wall_stamp_ns) *
                         1e-6);
  }
  ASSERT_FALSE(latency_ms.empty());
  std::sort(latency_ms.begin(), latency_ms.end());
  EXPECT_GE(latency_ms.front(), 30.0);  // 40 ms - 5 sigma of the jitter
  EXPECT_NEAR(latency_ms[latency_ms.size() / 2], 40.0, 5.0) << "median";

  const protocol::NetworkCounters c = link.receiver->networkCounters();
  const protocol::LinkCounters& from_agent = c.by_sender.at(0);
  EXPECT_EQ(from_agent.dropped(), kSent - seqs.size());  // every lost sample was an emulator drop
  EXPECT_NEAR(from_agent.delayMean(), 0.040, 0.001);     // the model's delays
  EXPECT_EQ(c.queued, 0u);
  const protocol::NetworkStats stats = link.receiver->networkStats();
  EXPECT_EQ(stats.datagrams_dropped, c.total.dropped());
  EXPECT_GT(stats.delay_mean_ms, 35.0);
}

TEST(EmulatedTransportTest, TheSameSeedDropsTheSameSamples) {
  auto run = [](uint64_t seed, uint32_t domain) {
    Link link = makeLink(domain, lossy(seed, 0.4));
    EXPECT_TRUE(link.reader && matched(link));
    return link.reader ? stream(link, 120, std::chrono::milliseconds(4)) : std::set<uint32_t>{};
  };
  const std::set<uint32_t> first = run(7, testDomain(19));
  const std::set<uint32_t> again = run(7, testDomain(20));
  const std::set<uint32_t> other = run(8, testDomain(21));
  EXPECT_GT(first.size(), 40u);
  EXPECT_LT(first.size(), 105u);
  EXPECT_EQ(first, again);
  EXPECT_NE(first, other);
}

TEST(EmulatedTransportTest, KeepsOrderPerLinkUnlessAskedNotTo) {
  // Jitter far above the gap: with keep_order every sample still arrives (in order); without it
  // they overtake each other and DDS drops each best-effort sample older than one it delivered.
  auto run = [](bool keep_order, uint32_t domain) {
    protocol::NetworkEmulation e = lossy(4, 0.0);
    e.defaults.latency_mean_s = 0.030;
    e.defaults.latency_jitter_s = 0.010;
    e.defaults.keep_order = keep_order;
    Link link = makeLink(domain, e);
    EXPECT_TRUE(link.reader && matched(link));
    return link.reader ? stream(link, 100, std::chrono::milliseconds(2)).size() : 0u;
  };
  EXPECT_EQ(run(true, testDomain(33)), 100u);
  EXPECT_LT(run(false, testDomain(34)), 90u);
}

TEST(EmulatedTransportTest, ImpairedMetatrafficBlocksDiscovery) {
  protocol::NetworkEmulation e = lossy(1, 1.0);
  e.impair_metatraffic = true;
  Link link = makeLink(testDomain(23), e);
  ASSERT_TRUE(link.reader);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(link.receiver->discoveredParticipants(), 0u);
  EXPECT_EQ(link.reader->matchedWriters(), 0u);
  EXPECT_GT(link.receiver->networkCounters().by_sender.at(0).dropped(), 0u);
}

TEST(EmulatedTransportTest, ReliableTopicsRepairLossesInsideDds) {
  const uint32_t d = testDomain(25);
  auto sender = make(config(d, 1, 2, 1));  // the world's index: events are the world's
  ParticipantConfig rc = config(d, 0, 2, 1);
  rc.emulation = lossy(5, 0.3);
  rc.emulation.impair_metatraffic = true;  // heartbeats and acknacks are lost too
  auto receiver = make(rc);
  ASSERT_TRUE(sender && receiver);
  auto writer = std::move(sender->createWriter<protocol::Event>()).value();
  auto reader = std::move(receiver->createReader<protocol::Event>()).value();
  ASSERT_TRUE(
      waitUntil([&] { return writer->matchedReaders() == 1 && reader->matchedWriters() == 1; },
                std::chrono::seconds(20)));
  constexpr uint32_t kEvents = 40;
  for (uint32_t i = 1; i <= kEvents; ++i) {
    protocol::Event e;
    e.seq = i;
    e.kind = protocol::EventKind::kCollisionObstacle;
    ASSERT_TRUE(writer->publish(e).ok());
  }
  std::vector<protocol::Event> got;
  EXPECT_TRUE(waitUntil(
      [&] {
        reader->take(got);
        return got.size() >= kEvents;
      },
      std::chrono::seconds(20)));
  EXPECT_EQ(got.size(), kEvents);
  EXPECT_GT(receiver->networkCounters().total.dropped(), 0u);
}

TEST(EmulatedTransportTest, EmulationCanChangeAtRunTime) {
  Link link = makeLink(testDomain(27), lossy(2, 0.0));
  ASSERT_TRUE(link.reader && matched(link));
  EXPECT_GT(stream(link, 30, std::chrono::milliseconds(5)).size(), 25u);
  ASSERT_TRUE(link.receiver->setEmulation(lossy(2, 1.0)).ok());
  std::vector<protocol::AgentTrajectory> got;
  for (uint32_t seq = 100; seq < 130; ++seq) {
    ASSERT_TRUE(link.writer->publish(sample(seq)).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    link.reader->take(got);
  }
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(link.receiver->setEmulation(lossy(2, -1.0)).ok());
}

}  // namespace
}  // namespace flip::transport
