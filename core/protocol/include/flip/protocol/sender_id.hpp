// Who sent a datagram or a sample: FLIP participants carry their run index in an explicit RTPS
// GUID prefix ("FLIP", index, incarnation). Pure: bytes in, ids out.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

namespace flip::protocol {

using GuidPrefix = std::array<uint8_t, 12>;

// Prefix layout: bytes 0..3 "FLIP"; 4..7 the participant index (big endian), so Fast DDS sees each
// participant as its own process and never short-cuts the transport; 8..11 an incarnation nonce,
// so that a restarted process is a new DDS participant with fresh sequence numbers.
struct SenderId {
  uint32_t index = 0;        // participant index within the run
  uint32_t incarnation = 0;  // differs between runs of the same index
};

GuidPrefix makeGuidPrefix(uint32_t index, uint32_t incarnation);

// The sender encoded in a 12-byte GUID prefix, or nullopt if it is not a FLIP prefix.
std::optional<SenderId> parseGuidPrefix(const uint8_t* prefix);

// The sender of an RTPS datagram (header bytes 8..19 are the sender's GUID prefix); nullopt when
// the datagram is shorter than an RTPS header, is not RTPS, or comes from a foreign participant.
std::optional<SenderId> datagramSender(const uint8_t* data, size_t size);

// Under DDS-Security Fast DDS's PKI-DH replaces the prefix we set: bytes 0..5 are the SHA-256 of
// the identity certificate's DER subject shifted right by one bit with bit 0x80 of byte 0 set,
// bytes 6..11 a hash of the original GUID (so a restart still gives a new prefix). The sender is
// then known by the identity it authenticated with, which is stronger than a claimed index.
using IdentityTag = std::array<uint8_t, 6>;
constexpr size_t kSubjectDigestSize = 32;

// Bytes 0..5 of the prefix of a participant whose certificate subject has this SHA-256 digest.
IdentityTag identityTagFromSubjectDigest(const std::array<uint8_t, kSubjectDigestSize>& digest);

// True when a prefix carries an identity (bit 0x80 of byte 0): a FLIP prefix starts with 'F'.
bool isAuthenticatedPrefix(const uint8_t* prefix);

// Who a GUID prefix belongs to. Plain runs: FLIP prefixes only. Secured runs (after addIdentity):
// only prefixes whose identity tag is one of the run's, the index from the tag and the
// incarnation from bytes 6..9; a FLIP prefix is then nobody, as it never authenticated.
class SenderDirectory {
 public:
  void addIdentity(const IdentityTag& tag, uint32_t index);
  bool secured() const { return !identities_.empty(); }

  std::optional<SenderId> resolve(const uint8_t* prefix) const;
  // As protocol::datagramSender, with this directory's rules.
  std::optional<SenderId> datagramSender(const uint8_t* data, size_t size) const;

 private:
  std::map<IdentityTag, uint32_t> identities_;
};

// Metadata of an accepted sample: who published it and when it was sent and taken.
struct ReceiveInfo {
  SenderId sender;              // the publishing participant
  int64_t source_wall_ns = 0;   // DDS source timestamp (sender's CLOCK_REALTIME), ns
  int64_t receive_wall_ns = 0;  // receiver's CLOCK_REALTIME when taken, ns
};

}  // namespace flip::protocol
