// Who sent a datagram or a sample: FLIP participants carry their run index in an explicit RTPS
// GUID prefix ("FLIP", index, incarnation). Pure: bytes in, ids out.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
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

// Metadata of an accepted sample: who published it and when it was sent and taken.
struct ReceiveInfo {
  SenderId sender;              // the publishing participant
  int64_t source_wall_ns = 0;   // DDS source timestamp (sender's CLOCK_REALTIME), ns
  int64_t receive_wall_ns = 0;  // receiver's CLOCK_REALTIME when taken, ns
};

}  // namespace flip::protocol
