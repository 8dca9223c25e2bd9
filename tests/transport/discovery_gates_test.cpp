// The transport's discovery gates and RTPS readers (pure: synthetic datagrams, explicit times):
// the SPDP announcement hash, the SEDP heartbeat and ACKNACK readers, the announcement gate, the
// heartbeat gate, the two as one DiscoveryGates component, and the census classification.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "announcement_gate.hpp"
#include "discovery_gates.hpp"
#include "heartbeat_gate.hpp"
#include "rtps_census.hpp"
#include "rtps_wire.hpp"

namespace flip::transport::detail {
namespace {

using Bytes = std::vector<uint8_t>;
using namespace std::chrono_literals;

constexpr uint8_t kLittle = 0x01;

// "RTPS", version 2.3, vendor, GUID prefix "FLIP" index 7 incarnation 1.
Bytes rtpsHeader() {
  Bytes header = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f, 'F', 'L', 'I', 'P'};
  for (uint8_t b : {0, 0, 0, 7, 0, 0, 0, 1}) {
    header.push_back(b);
  }
  return header;
}

// An RTPS datagram under construction: header, then submessages (little endian unless told).
struct Datagram {
  Bytes bytes = rtpsHeader();

  Datagram& sub(uint8_t id, const Bytes& body, uint8_t flags = kLittle) {
    bytes.push_back(id);
    bytes.push_back(flags);
    const auto n = static_cast<uint16_t>(body.size());
    if ((flags & kLittle) != 0) {
      bytes.push_back(static_cast<uint8_t>(n & 0xff));
      bytes.push_back(static_cast<uint8_t>(n >> 8));
    } else {
      bytes.push_back(static_cast<uint8_t>(n >> 8));
      bytes.push_back(static_cast<uint8_t>(n & 0xff));
    }
    bytes.insert(bytes.end(), body.begin(), body.end());
    return *this;
  }
  const uint8_t* data() const { return bytes.data(); }
  uint32_t size() const { return static_cast<uint32_t>(bytes.size()); }
};

Bytes entity(uint32_t id) {
  return {static_cast<uint8_t>(id >> 24), static_cast<uint8_t>(id >> 16),
          static_cast<uint8_t>(id >> 8), static_cast<uint8_t>(id)};
}

void appendSequence(Bytes& b, int64_t sn, bool little = true) {
  const auto high = static_cast<uint32_t>(sn >> 32);
  const auto low = static_cast<uint32_t>(sn);
  for (uint32_t word : {high, low}) {
    for (int i = 0; i < 4; ++i) {
      b.push_back(static_cast<uint8_t>(word >> (little ? 8 * i : 8 * (3 - i))));
    }
  }
}

Bytes dataBody(uint32_t writer, const Bytes& payload) {
  Bytes b{0, 0, 16, 0};  // extraFlags, octetsToInlineQos
  const Bytes reader = entity(0x000100c7);
  b.insert(b.end(), reader.begin(), reader.end());
  const Bytes w = entity(writer);
  b.insert(b.end(), w.begin(), w.end());
  appendSequence(b, 1);
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

Bytes heartbeatBody(uint32_t writer, int64_t first, int64_t last, bool little = true) {
  Bytes b = entity(writer - 0x02 + 0x07);  // the matching reader id
  const Bytes w = entity(writer);
  b.insert(b.end(), w.begin(), w.end());
  appendSequence(b, first, little);
  appendSequence(b, last, little);
  b.insert(b.end(), {1, 0, 0, 0});  // count
  return b;
}

Bytes ackNackBody(uint32_t writer, int64_t base) {
  Bytes b = entity(writer - 0x02 + 0x07);
  const Bytes w = entity(writer);
  b.insert(b.end(), w.begin(), w.end());
  appendSequence(b, base);
  b.insert(b.end(), {0, 0, 0, 0, 1, 0, 0, 0});  // numBits 0, count
  return b;
}

Bytes timestamp(uint8_t seconds) { return {seconds, 0, 0, 0, 0, 0, 0, 0}; }

TEST(SpdpAnnouncementHash, IgnoresTheTimestampAndTheVendorSubmessage) {
  Datagram a, b, c;
  a.sub(rtps_id::kInfoTimestamp, timestamp(1)).sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 2}));
  b.sub(rtps_id::kInfoTimestamp, timestamp(9))
      .sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 2}))
      .sub(0x80, Bytes(8, 0));
  c.sub(rtps_id::kInfoTimestamp, timestamp(1)).sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 3}));
  ASSERT_TRUE(spdpAnnouncementHash(a.data(), a.size()).has_value());
  EXPECT_EQ(spdpAnnouncementHash(a.data(), a.size()), spdpAnnouncementHash(b.data(), b.size()));
  EXPECT_NE(spdpAnnouncementHash(a.data(), a.size()), spdpAnnouncementHash(c.data(), c.size()));
}

TEST(SpdpAnnouncementHash, RefusesEverythingElse) {
  Datagram user, mixed, truncated, empty;
  user.sub(rtps_id::kData, dataBody(0x00000102, {1}));
  mixed.sub(rtps_id::kData, dataBody(kSpdpWriter, {1}))
      .sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 1, 1));
  truncated.sub(rtps_id::kData, dataBody(kSpdpWriter, {1}));
  truncated.bytes.resize(truncated.bytes.size() - 3);
  empty.sub(rtps_id::kInfoTimestamp, timestamp(1));
  EXPECT_FALSE(spdpAnnouncementHash(user.data(), user.size()));
  EXPECT_FALSE(spdpAnnouncementHash(mixed.data(), mixed.size()));
  EXPECT_FALSE(spdpAnnouncementHash(truncated.data(), truncated.size()));
  EXPECT_FALSE(spdpAnnouncementHash(empty.data(), empty.size()));
  const uint8_t garbage[30] = {'R', 'T', 'P', 'X'};
  EXPECT_FALSE(spdpAnnouncementHash(garbage, sizeof garbage));
  EXPECT_FALSE(spdpAnnouncementHash(nullptr, 0));
}

TEST(SedpHeartbeats, ReadsPureHeartbeatDatagramsInEitherByteOrder) {
  Datagram little, big;
  little.sub(rtps_id::kInfoDestination, Bytes(12, 0x46))
      .sub(rtps_id::kHeartbeat, heartbeatBody(kSedpSubscriptionsWriter, 1, 4))
      .sub(0x80, Bytes(56, 0));
  const int64_t high = (int64_t{1} << 32) + 5;  // both halves of the sequence number matter
  big.sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 2, high, false), 0x00);
  const auto l = sedpHeartbeats(little.data(), little.size());
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].first, kSedpSubscriptionsWriter);
  EXPECT_EQ(l[0].second, 4);
  const auto b = sedpHeartbeats(big.data(), big.size());
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].first, kSedpPublicationsWriter);
  EXPECT_EQ(b[0].second, high);
}

TEST(SedpHeartbeats, IgnoresDataPiggybacksAndUserWriters) {
  Datagram piggyback, user;
  piggyback.sub(rtps_id::kData, dataBody(kSedpPublicationsWriter, {1}))
      .sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 1, 1));
  user.sub(rtps_id::kHeartbeat, heartbeatBody(0x00000102, 1, 1));
  EXPECT_TRUE(sedpHeartbeats(piggyback.data(), piggyback.size()).empty());
  EXPECT_TRUE(sedpHeartbeats(user.data(), user.size()).empty());
}

TEST(SedpAckNacks, ReadsTheBaseOfEveryBuiltinAckNack) {
  Datagram d;
  d.sub(rtps_id::kInfoDestination, Bytes(12, 0x46))
      .sub(rtps_id::kAckNack, ackNackBody(kSedpPublicationsWriter, 3))
      .sub(rtps_id::kAckNack, ackNackBody(kSedpSubscriptionsWriter, 7))
      .sub(rtps_id::kAckNack, ackNackBody(0x00000102, 9));
  const auto acks = sedpAckNacks(d.data(), d.size());
  ASSERT_EQ(acks.size(), 2u);
  EXPECT_EQ(acks[0], std::make_pair(kSedpPublicationsWriter, int64_t{3}));
  EXPECT_EQ(acks[1], std::make_pair(kSedpSubscriptionsWriter, int64_t{7}));
}

TEST(AnnouncementGate, SendsUntilThePeerKnowsUsThenOncePerInterval) {
  const auto t0 = AnnouncementGate::Clock::time_point{} + 100s;
  AnnouncementGate gate(3000ms);
  const uint64_t dest = 42;
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0));
  // Unknown peer: the second copy interval / 15 after the first (a peer just up may have
  // dropped it).
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 100ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 600ms));
  // A new incarnation heard: the next copy goes at once.
  gate.announcementFrom(5, 77);
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 700ms));
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 800ms));
  // It talks endpoint discovery: once per interval.
  gate.knownBy(5, 77);
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 1700ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 3800ms));
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 5000ms));
  // A changed announcement always goes.
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 5100ms));
  // A restarted peer (or one claiming its index) knows nothing of us, and from now on the index
  // is never taken to know us: copies interval / 15, / 6, / 3, / 1.5 apart, then once per
  // interval.
  gate.announcementFrom(5, 78);
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 5200ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 5400ms));
  gate.knownBy(5, 78);
  EXPECT_FALSE(gate.allow(dest, 5, 0xdef, t0 + 5800ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 5900ms));
  EXPECT_FALSE(gate.allow(dest, 5, 0xdef, t0 + 6800ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 6900ms));
  EXPECT_FALSE(gate.allow(dest, 5, 0xdef, t0 + 8800ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 8900ms));
  EXPECT_FALSE(gate.allow(dest, 5, 0xdef, t0 + 11800ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 11900ms));
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 14900ms));  // at most the interval apart
  EXPECT_EQ(gate.suppressed(), 8u);
}

TEST(AnnouncementGate, OnceDataFlowsBothWaysOneCopyPerDataRefresh) {
  const auto t0 = AnnouncementGate::Clock::time_point{} + 100s;
  AnnouncementGate gate(3000ms, 30000ms);
  const uint64_t dest = 42;
  gate.announcementFrom(5, 77);
  gate.knownBy(5, 77);
  auto both = [&](std::chrono::seconds at) {
    gate.dataTo(5, t0 + at);
    gate.dataFrom(5, 77, t0 + at);
  };
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0));
  // Data both ways, but for the first data_refresh the copies go at the interval rule.
  both(9s);
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 10s));
  both(19s);
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 20s));
  // From then on one per data_refresh.
  both(29s);
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 30s));
  both(39s);
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 40s));
  both(49s);
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 50s));
  // The data stops: within half a data_refresh still thinned, then the interval rule again.
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 60s));
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 65s));
  // Data again, both ways: thinned at once (this content has gone out since t0).
  both(66s);
  EXPECT_FALSE(gate.allow(dest, 5, 0xabc, t0 + 70s));
  both(90s);
  EXPECT_TRUE(gate.allow(dest, 5, 0xabc, t0 + 95s));
  // A changed announcement goes, and starts a new data_refresh at the interval rule.
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 96s));
  both(100s);
  EXPECT_TRUE(gate.allow(dest, 5, 0xdef, t0 + 106s));
  EXPECT_EQ(gate.suppressed(), 4u);
}

TEST(AnnouncementGate, DataOneWayOrFromAnotherIncarnationThinsNothing) {
  const auto t0 = AnnouncementGate::Clock::time_point{} + 100s;
  AnnouncementGate gate(3000ms, 30000ms);
  gate.announcementFrom(5, 77);
  gate.knownBy(5, 77);
  gate.announcementFrom(6, 7);
  gate.knownBy(6, 7);
  gate.announcementFrom(8, 3);
  gate.knownBy(8, 3);
  EXPECT_TRUE(gate.allow(50, 5, 1, t0));
  EXPECT_TRUE(gate.allow(60, 6, 1, t0));
  EXPECT_TRUE(gate.allow(80, 8, 1, t0));
  gate.dataTo(5, t0 + 39s);       // we send to 5, it sends nothing (a recorder)
  gate.dataFrom(6, 7, t0 + 39s);  // 6 sends to us, we send nothing to it
  gate.dataTo(8, t0 + 39s);       // 8's data comes from an incarnation we never heard
  gate.dataFrom(8, 4, t0 + 39s);
  EXPECT_TRUE(gate.allow(50, 5, 1, t0 + 40s));
  EXPECT_TRUE(gate.allow(60, 6, 1, t0 + 40s));
  EXPECT_TRUE(gate.allow(80, 8, 1, t0 + 40s));
  // A peer's restart forgets its data: the new incarnation has to send its own.
  gate.dataFrom(5, 77, t0 + 41s);
  gate.announcementFrom(5, 78);
  gate.dataTo(5, t0 + 42s);
  EXPECT_TRUE(gate.allow(50, 5, 1, t0 + 43s));  // the first copy to a new incarnation
  EXPECT_TRUE(gate.allow(50, 5, 1, t0 + 80s));
  EXPECT_EQ(gate.suppressed(), 0u);
  // Off (no data_refresh): data changes nothing.
  AnnouncementGate off(3000ms);
  off.announcementFrom(5, 77);
  off.knownBy(5, 77);
  EXPECT_TRUE(off.allow(50, 5, 1, t0));
  off.dataTo(5, t0 + 39s);
  off.dataFrom(5, 77, t0 + 39s);
  EXPECT_TRUE(off.allow(50, 5, 1, t0 + 40s));
}

TEST(AnnouncementGate, KeepsDestinationsApart) {
  const auto t0 = AnnouncementGate::Clock::time_point{} + 100s;
  AnnouncementGate gate(3000ms);
  gate.knownBy(1, 1);
  gate.knownBy(2, 1);
  EXPECT_TRUE(gate.allow(10, 1, 1, t0));
  EXPECT_TRUE(gate.allow(20, 2, 1, t0));
  EXPECT_FALSE(gate.allow(10, 1, 1, t0 + 1s));
  EXPECT_TRUE(gate.allow(30, std::nullopt, 1, t0 + 1s));  // a foreign port: its own destination
}

TEST(HeartbeatGate, SuppressesOnlyWhatThePeerAlreadyHolds) {
  const auto t0 = HeartbeatGate::Clock::time_point{} + 100s;
  HeartbeatGate gate(10s, 1);
  const uint32_t w = kSedpPublicationsWriter;
  // Never answered: every heartbeat goes.
  EXPECT_TRUE(gate.allow(3, w, 2, t0));
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 1s));
  // It holds 1..2: one heartbeat still goes (a reader stops its preemptive ACKNACKs on it), then
  // none until the refresh.
  gate.onAckNack(3, 9, w, 3);
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 2s));
  EXPECT_FALSE(gate.allow(3, w, 2, t0 + 3s));
  EXPECT_FALSE(gate.allow(3, w, 2, t0 + 11s));
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 12s));
  // New data is news.
  EXPECT_TRUE(gate.allow(3, w, 3, t0 + 13s));
  // Another writer and another peer have their own state.
  EXPECT_TRUE(gate.allow(3, kSedpSubscriptionsWriter, 2, t0 + 13s));
  EXPECT_TRUE(gate.allow(4, w, 2, t0 + 13s));
  // A re-created reader (base back to 1) gets heartbeats again.
  gate.onAckNack(3, 9, w, 1);
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 14s));
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 15s));
  // A second incarnation answering for index 3: never gated again, whatever it acknowledges.
  gate.onAckNack(3, 9, w, 3);
  gate.onAckNack(3, 10, w, 3);
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 16s));
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 17s));
  gate.onAckNack(3, 9, w, 3);
  EXPECT_TRUE(gate.allow(3, w, 2, t0 + 18s));
  EXPECT_EQ(gate.suppressed(), 2u);
}

// Both gates behind one component: 127.0.0.1:7410 + 2 i is participant i's metatraffic port, for
// participants 0..31.
DiscoveryGateParams bothGates() {
  DiscoveryGateParams p;
  p.announcement_min_interval = 3000ms;
  p.heartbeat_refresh = 10000ms;
  auto peers = std::make_shared<std::unordered_map<uint64_t, uint32_t>>();
  for (uint32_t i = 0; i < 32; ++i) (*peers)[destinationKey(0x7f000001, 7410 + 2 * i)] = i;
  p.peer_of_destination = peers;
  return p;
}

TEST(DiscoveryGates, ClassifyOnlyWhatAGateThatIsOnActsOn) {
  Datagram announcement, heartbeat, user;
  announcement.sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 2}));
  heartbeat.sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 1, 4));
  user.sub(rtps_id::kData, dataBody(0x00000102, {1}));
  DiscoveryGates gates(bothGates());
  EXPECT_TRUE(gates.classify(announcement.data(), announcement.size())->announcement);
  EXPECT_EQ(gates.classify(heartbeat.data(), heartbeat.size())->heartbeats.size(), 1u);
  EXPECT_FALSE(gates.classify(user.data(), user.size()));
  DiscoveryGateParams announcements_only = bothGates();
  announcements_only.heartbeat_refresh = 0ms;
  DiscoveryGates a(announcements_only);
  EXPECT_TRUE(a.classify(announcement.data(), announcement.size()));
  EXPECT_FALSE(a.classify(heartbeat.data(), heartbeat.size()));
  EXPECT_TRUE(bothGates().any());
  EXPECT_FALSE(DiscoveryGateParams{}.any());
}

TEST(DiscoveryGates, HeartbeatsToAPeerThatHoldsEverythingStopAfterOneWhatArrivedSays) {
  const auto t0 = DiscoveryGates::Clock::time_point{} + 100s;
  DiscoveryGates gates(bothGates());
  Datagram heartbeat;
  heartbeat.sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 1, 2));
  const auto out = gates.classify(heartbeat.data(), heartbeat.size());
  ASSERT_TRUE(out);
  const uint32_t localhost = 0x7f000001;
  const uint32_t peer7 = 7410 + 2 * 7;
  EXPECT_TRUE(gates.allow(*out, localhost, peer7, t0));
  // Participant 7 (the header's sender) acknowledges 1..2 of our publications writer.
  Datagram ack;
  ack.sub(rtps_id::kAckNack, ackNackBody(kSedpPublicationsWriter, 3));
  gates.onArrival(ack.data(), ack.size(), 7, 1, t0);
  EXPECT_TRUE(gates.allow(*out, localhost, peer7, t0 + 1s));   // the one after the first ACKNACK
  EXPECT_FALSE(gates.allow(*out, localhost, peer7, t0 + 2s));  // then none until the refresh
  EXPECT_TRUE(gates.allow(*out, localhost, 7411, t0 + 2s));    // a port outside the layout
  EXPECT_TRUE(gates.allow(*out, localhost, 7410 + 2 * 8, t0 + 2s));  // another peer
  EXPECT_EQ(gates.heartbeatsSuppressed(), 1u);
  EXPECT_EQ(gates.announcementsSuppressed(), 0u);
}

TEST(DiscoveryGates, AnnouncementsThinOutOnceThePeerTalksToUsAndResumeWhenItRestarts) {
  const auto t0 = DiscoveryGates::Clock::time_point{} + 100s;
  DiscoveryGates gates(bothGates());
  Datagram announcement;
  announcement.sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 2}));
  const auto out = gates.classify(announcement.data(), announcement.size());
  ASSERT_TRUE(out);
  const uint32_t host = 0x7f000001;
  const uint32_t peer7 = 7410 + 2 * 7;
  Datagram sedp;  // endpoint discovery from participant 7: it has our announcement
  sedp.sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 1, 1));
  gates.onArrival(sedp.data(), sedp.size(), 7, 1, t0);
  EXPECT_TRUE(gates.allow(*out, host, peer7, t0));
  EXPECT_FALSE(gates.allow(*out, host, peer7, t0 + 1s));
  EXPECT_TRUE(gates.allow(*out, host, peer7, t0 + 3s));
  // Its restart announces a new incarnation: our next copy goes at once.
  Datagram theirs;
  theirs.sub(rtps_id::kData, dataBody(kSpdpWriter, {9}));
  gates.onArrival(theirs.data(), theirs.size(), 7, 2, t0);
  EXPECT_TRUE(gates.allow(*out, host, peer7, t0 + 3100ms));
  EXPECT_EQ(gates.announcementsSuppressed(), 1u);
}

TEST(DiscoveryGates, UserDataBothWaysThinsTheAnnouncementsToThatPeer) {
  const auto t0 = DiscoveryGates::Clock::time_point{} + 100s;
  DiscoveryGateParams params = bothGates();
  params.announcement_data_refresh = 30000ms;
  auto peers =
      std::make_shared<std::unordered_map<uint64_t, uint32_t>>(*params.peer_of_destination);
  (*peers)[destinationKey(0x7f000001, 7411 + 2 * 7)] = 7;  // 7's user port
  params.peer_of_destination = peers;
  DiscoveryGates gates(params);
  EXPECT_TRUE(gates.tracksData());
  Datagram announcement, theirs, builtin, user;
  announcement.sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 2}));
  theirs.sub(rtps_id::kData, dataBody(kSpdpWriter, {9}));
  builtin.sub(rtps_id::kInfoTimestamp, timestamp(1)).sub(rtps_id::kData, dataBody(0x000200c2, {1}));
  user.sub(rtps_id::kInfoTimestamp, timestamp(1)).sub(rtps_id::kData, dataBody(0x00000102, {1}));
  const auto spdp = gates.classify(announcement.data(), announcement.size());
  ASSERT_TRUE(spdp);
  const uint32_t host = 0x7f000001;
  const uint32_t meta7 = 7410 + 2 * 7;
  gates.onArrival(theirs.data(), theirs.size(), 7, 1, t0);
  EXPECT_TRUE(gates.allow(*spdp, host, meta7, t0));
  EXPECT_TRUE(gates.allow(*spdp, host, meta7, t0 + 30s));
  // Builtin data from 7 and our sends to a port outside the run say nothing.
  gates.onArrival(builtin.data(), builtin.size(), 7, 1, t0 + 39s);
  gates.sentTo({{host, 9999}}, t0 + 39s);
  EXPECT_TRUE(gates.allow(*spdp, host, meta7, t0 + 40s));
  // Its user data to us and ours to its user port: one copy per 30 s.
  gates.onArrival(user.data(), user.size(), 7, 1, t0 + 45s);
  gates.sentTo({{host, 7411 + 2 * 7}}, t0 + 45s);
  EXPECT_FALSE(gates.allow(*spdp, host, meta7, t0 + 50s));
  EXPECT_TRUE(gates.allow(*spdp, host, meta7, t0 + 70s));
  EXPECT_EQ(gates.announcementsSuppressed(), 1u);
  // Without the announcement gate there is nothing to track.
  params.announcement_min_interval = 0ms;
  EXPECT_FALSE(DiscoveryGates(params).tracksData());
}

// An INFO_DST submessage naming `prefix`.
Bytes destination(const protocol::GuidPrefix& prefix) {
  return Bytes(prefix.begin(), prefix.end());
}

TEST(DiscoveryGates, OnlyTrafficAddressedToUsSaysWhatAPeerHasOfOurs) {
  const auto t0 = DiscoveryGates::Clock::time_point{} + 100s;
  DiscoveryGateParams params = bothGates();
  params.own_prefix = protocol::makeGuidPrefix(20, 2);  // a restarted world
  DiscoveryGates gates(params);
  const protocol::GuidPrefix predecessor = protocol::makeGuidPrefix(20, 1);
  Datagram heartbeat;
  heartbeat.sub(rtps_id::kHeartbeat, heartbeatBody(kSedpPublicationsWriter, 1, 6));
  const auto beat = gates.classify(heartbeat.data(), heartbeat.size());
  ASSERT_TRUE(beat);
  const uint32_t host = 0x7f000001;
  const uint32_t peer7 = 7410 + 2 * 7;
  EXPECT_TRUE(gates.allow(*beat, host, peer7, t0));
  // Participant 7 still acknowledges the dead predecessor's writer (it had 9 changes) on our
  // ports: that is not what it holds of ours, so our heartbeats keep going.
  Datagram stale;
  stale.sub(rtps_id::kInfoDestination, destination(predecessor))
      .sub(rtps_id::kAckNack, ackNackBody(kSedpPublicationsWriter, 10));
  gates.onArrival(stale.data(), stale.size(), 7, 1, t0);
  EXPECT_TRUE(gates.allow(*beat, host, peer7, t0 + 1s));
  EXPECT_TRUE(gates.allow(*beat, host, peer7, t0 + 2s));
  EXPECT_EQ(gates.heartbeatsSuppressed(), 0u);
  // Its ACKNACK to us does.
  Datagram ours;
  ours.sub(rtps_id::kInfoDestination, destination(params.own_prefix))
      .sub(rtps_id::kAckNack, ackNackBody(kSedpPublicationsWriter, 7));
  gates.onArrival(ours.data(), ours.size(), 7, 1, t0);
  EXPECT_TRUE(gates.allow(*beat, host, peer7, t0 + 3s));  // the one after its first ACKNACK
  EXPECT_FALSE(gates.allow(*beat, host, peer7, t0 + 4s));
  // Announcements: the stale traffic did not make us think it knows us (0.5 s resends).
  Datagram announcement;
  announcement.sub(rtps_id::kData, dataBody(kSpdpWriter, {1, 2}));
  const auto spdp = gates.classify(announcement.data(), announcement.size());
  ASSERT_TRUE(spdp);
  DiscoveryGates fresh(params);
  fresh.onArrival(stale.data(), stale.size(), 7, 1, t0);
  EXPECT_TRUE(fresh.allow(*spdp, host, peer7, t0));
  EXPECT_TRUE(fresh.allow(*spdp, host, peer7, t0 + 600ms));
}

TEST(RtpsCensus, ClassifiesSubmessagesByKindAndFamily) {
  Datagram d;
  d.sub(rtps_id::kInfoTimestamp, timestamp(1))
      .sub(rtps_id::kData, dataBody(kSpdpWriter, {1}))
      .sub(rtps_id::kHeartbeat, heartbeatBody(kSedpSubscriptionsWriter, 1, 1))
      .sub(rtps_id::kAckNack, ackNackBody(kSedpPublicationsWriter, 1))
      .sub(rtps_id::kData, dataBody(0x00000102, {1}));
  const auto m = parseSubmessages(d.data(), d.size());
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0].kind, RtpsKind::kData);
  EXPECT_EQ(m[0].family, RtpsFamily::kSpdp);
  EXPECT_EQ(m[1].kind, RtpsKind::kHeartbeat);
  EXPECT_EQ(m[1].family, RtpsFamily::kSedpSubscriptions);
  EXPECT_EQ(m[2].kind, RtpsKind::kAckNack);
  EXPECT_EQ(m[2].family, RtpsFamily::kSedpPublications);
  EXPECT_EQ(m[3].family, RtpsFamily::kUser);
  EXPECT_STREQ(familyName(m[1].family), "sedp_sub");
  EXPECT_STREQ(kindName(m[2].kind), "acknack");
}

}  // namespace
}  // namespace flip::transport::detail
