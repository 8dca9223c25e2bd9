// Reading RTPS datagrams on the wire (RTPS 2.3, section 9.4): the submessage walk and the few
// fields the census and the gates need. Pure: no Fast DDS types; tolerant of garbage.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>

namespace flip::transport::detail {

inline constexpr uint32_t kRtpsHeaderSize = 20;

namespace rtps_id {
inline constexpr uint8_t kPad = 0x01;
inline constexpr uint8_t kAckNack = 0x06;
inline constexpr uint8_t kHeartbeat = 0x07;
inline constexpr uint8_t kGap = 0x08;
inline constexpr uint8_t kInfoTimestamp = 0x09;
inline constexpr uint8_t kInfoDestination = 0x0e;
inline constexpr uint8_t kNackFrag = 0x12;
inline constexpr uint8_t kHeartbeatFrag = 0x13;
inline constexpr uint8_t kData = 0x15;
inline constexpr uint8_t kDataFrag = 0x16;
inline constexpr uint8_t kVendorSpecific = 0x80;  // and above; Fast DDS's statistics module
}  // namespace rtps_id

struct WireSubmessage {
  uint8_t id = 0;
  bool little_endian = false;
  const uint8_t* body = nullptr;  // after the 4-byte submessage header
  uint32_t body_size = 0;

  uint32_t u32(uint32_t at) const {
    const uint8_t* p = body + at;
    return little_endian ? uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) |
                               (uint32_t{p[3]} << 24)
                         : (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) |
                               uint32_t{p[3]};
  }
  // A sequence number: int32 high, uint32 low.
  int64_t sequence(uint32_t at) const {
    return (static_cast<int64_t>(static_cast<int32_t>(u32(at))) << 32) | u32(at + 4);
  }
  // Offset of the writer entity id in the body, for the submessages that carry one.
  std::optional<uint32_t> writerIdOffset() const {
    switch (id) {
      case rtps_id::kData:
      case rtps_id::kDataFrag:
        return 8;  // extraFlags, octetsToInlineQos, readerId
      case rtps_id::kAckNack:
      case rtps_id::kHeartbeat:
      case rtps_id::kGap:
      case rtps_id::kNackFrag:
      case rtps_id::kHeartbeatFrag:
        return 4;  // readerId
      default:
        return std::nullopt;
    }
  }
  const uint8_t* writerId() const {
    const std::optional<uint32_t> at = writerIdOffset();
    return at && *at + 4 <= body_size ? body + *at : nullptr;
  }
};

// Calls visit(const WireSubmessage&) for each submessage; returns false (after visiting the good
// ones) when the datagram is not RTPS or a length runs past its end. visit may return false to
// stop early.
template <typename Visit>
bool forEachSubmessage(const uint8_t* data, uint32_t size, Visit&& visit) {
  if (data == nullptr || size < kRtpsHeaderSize || std::memcmp(data, "RTPS", 4) != 0) {
    return false;
  }
  uint32_t at = kRtpsHeaderSize;
  while (at + 4 <= size) {
    WireSubmessage m;
    m.id = data[at];
    m.little_endian = (data[at + 1] & 0x01) != 0;
    const uint32_t length = m.little_endian
                                ? uint32_t{data[at + 2]} | (uint32_t{data[at + 3]} << 8)
                                : (uint32_t{data[at + 2]} << 8) | uint32_t{data[at + 3]};
    const uint32_t end = length == 0 ? size : at + 4 + length;  // 0: to the end of the datagram
    if (end > size) {
      return false;
    }
    m.body = data + at + 4;
    m.body_size = end - at - 4;
    if (!visit(static_cast<const WireSubmessage&>(m))) {
      return true;
    }
    if (length == 0) {
      break;
    }
    at = end;
  }
  return true;
}

// Submessages that only decorate a datagram (time, destination, padding, vendor extensions such
// as Fast DDS's statistics) and never change what it carries.
inline bool isDecoration(uint8_t id) {
  return id == rtps_id::kInfoTimestamp || id == rtps_id::kInfoDestination || id == rtps_id::kPad ||
         id >= rtps_id::kVendorSpecific;
}

// The builtin SEDP writers (publications, subscriptions) and the SPDP writer.
inline bool isEntity(const uint8_t* id, uint32_t key_and_kind) {
  return id != nullptr && ((uint32_t{id[0]} << 24) | (uint32_t{id[1]} << 16) |
                           (uint32_t{id[2]} << 8) | uint32_t{id[3]}) == key_and_kind;
}
inline constexpr uint32_t kSpdpWriter = 0x000100c2;
inline constexpr uint32_t kSedpPublicationsWriter = 0x000003c2;
inline constexpr uint32_t kSedpSubscriptionsWriter = 0x000004c2;

}  // namespace flip::transport::detail
