// Tests of the FLIP GUID prefix encoding and of reading a datagram's sender from its RTPS header.
#include "flip/protocol/sender_id.hpp"
#include "flip/protocol/run_layout.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <algorithm>
#include <random>
#include <vector>

namespace flip::protocol {
namespace {

std::vector<uint8_t> rtpsDatagram(const GuidPrefix& prefix, size_t payload) {
  const uint8_t header[8] = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  std::vector<uint8_t> d(8 + prefix.size() + payload, 0xAB);
  std::copy(std::begin(header), std::end(header), d.begin());
  std::copy(prefix.begin(), prefix.end(), d.begin() + 8);
  return d;
}

TEST(SenderTest, PrefixRoundTripsIndexAndIncarnation) {
  std::mt19937_64 rng = flip_test::seededRng(7);
  for (int i = 0; i < 100; ++i) {
    const uint32_t index = rng();
    const uint32_t incarnation = rng();
    const GuidPrefix prefix = makeGuidPrefix(index, incarnation);
    const std::optional<SenderId> id = parseGuidPrefix(prefix.data());
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->index, index);
    EXPECT_EQ(id->incarnation, incarnation);
  }
}

TEST(SenderTest, ParticipantsDifferInTheProcessBytesFastDdsCompares) {
  // Fast DDS treats GUIDs equal in bytes 0..7 as one process and may skip the transport.
  const GuidPrefix a = makeGuidPrefix(3, 9);
  const GuidPrefix b = makeGuidPrefix(4, 9);
  EXPECT_FALSE(std::equal(a.begin(), a.begin() + 8, b.begin()));
}

TEST(SenderTest, ForeignPrefixIsNotASender) {
  GuidPrefix prefix = makeGuidPrefix(1, 2);
  prefix[0] = 0x01;  // an eProsima-generated prefix starts with the vendor id
  prefix[1] = 0x0f;
  EXPECT_FALSE(parseGuidPrefix(prefix.data()).has_value());
}

TEST(SenderTest, DatagramSenderReadsHeaderBytes8To19) {
  const std::vector<uint8_t> d = rtpsDatagram(makeGuidPrefix(42, 77), 64);
  const std::optional<SenderId> id = datagramSender(d.data(), d.size());
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->index, 42u);
  EXPECT_EQ(id->incarnation, 77u);
}

TEST(SenderTest, ShortOrNonRtpsDatagramsHaveNoSender) {
  std::vector<uint8_t> d = rtpsDatagram(makeGuidPrefix(1, 1), 0);
  EXPECT_FALSE(datagramSender(d.data(), d.size() - 1).has_value());
  EXPECT_FALSE(datagramSender(nullptr, 100).has_value());
  d[0] = 'X';
  EXPECT_FALSE(datagramSender(d.data(), d.size()).has_value());
}

TEST(SenderTest, RunLayoutPutsAgentsFirstThenWorldRecorderAndTools) {
  const RunLayout layout{120, 2};
  EXPECT_EQ(layout.agentIndex(7), 7u);
  EXPECT_EQ(layout.worldIndex(), 120u);
  EXPECT_EQ(layout.recorderIndex(), 121u);
  EXPECT_EQ(layout.toolIndex(1), 123u);
  EXPECT_EQ(layout.participantCount(), 124u);
}

TEST(SenderTest, TheIdentityTagIsTheSubjectDigestShiftedRightWithTheTopBitSet) {
  std::array<uint8_t, kSubjectDigestSize> digest{};
  digest[0] = 0x31;  // 0011 0001
  digest[1] = 0xE2;  // 1110 0010
  digest[2] = 0x45;
  digest[3] = 0x00;
  digest[4] = 0xFF;
  digest[5] = 0x01;
  const IdentityTag tag = identityTagFromSubjectDigest(digest);
  EXPECT_EQ(tag[0], 0x80 | (0x31 >> 1));
  EXPECT_EQ(tag[1], ((0x31 << 7) & 0xFF) | (0xE2 >> 1));
  EXPECT_EQ(tag[2], ((0xE2 << 7) & 0xFF) | (0x45 >> 1));
  EXPECT_EQ(tag[3], ((0x45 << 7) & 0xFF) | 0x00);
  EXPECT_EQ(tag[4], 0x7F);
  EXPECT_EQ(tag[5], 0x80);
  EXPECT_TRUE(isAuthenticatedPrefix(tag.data()));
  EXPECT_FALSE(isAuthenticatedPrefix(makeGuidPrefix(3, 9).data()));
}

TEST(SenderTest, ASecuredDirectoryKnowsOnlyTheRunsIdentities) {
  const SenderDirectory plain;
  EXPECT_FALSE(plain.secured());
  EXPECT_EQ(plain.resolve(makeGuidPrefix(4, 9).data())->index, 4u);

  SenderDirectory secured;
  const IdentityTag world = {0x98, 0xF1, 0x22, 0x19, 0x44, 0x6D};
  secured.addIdentity(world, 20);
  EXPECT_TRUE(secured.secured());
  GuidPrefix prefix{};
  std::copy(world.begin(), world.end(), prefix.begin());
  prefix[6] = 0x01;
  prefix[7] = 0x02;
  prefix[8] = 0x03;
  prefix[9] = 0x04;
  const std::optional<SenderId> id = secured.resolve(prefix.data());
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->index, 20u);
  EXPECT_EQ(id->incarnation, 0x01020304u);
  // A FLIP prefix never authenticated, and an unknown identity is nobody.
  EXPECT_FALSE(secured.resolve(makeGuidPrefix(20, 9).data()).has_value());
  prefix[5] ^= 1;
  EXPECT_FALSE(secured.resolve(prefix.data()).has_value());
  prefix[5] ^= 1;
  const std::vector<uint8_t> datagram = rtpsDatagram(prefix, 16);
  EXPECT_EQ(secured.datagramSender(datagram.data(), datagram.size())->index, 20u);
  EXPECT_FALSE(secured.datagramSender(datagram.data(), 10).has_value());
}

}  // namespace
}  // namespace flip::protocol
