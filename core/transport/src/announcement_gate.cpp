// The announcement gate's bookkeeping and the SPDP datagram hash.
#include "announcement_gate.hpp"

#include <cstring>

namespace flip::transport::detail {
namespace {

constexpr uint32_t kHeaderSize = 20;
constexpr uint8_t kData = 0x15;
constexpr uint8_t kInfoTimestamp = 0x09;
constexpr uint8_t kInfoDestination = 0x0e;
constexpr uint8_t kPad = 0x01;
constexpr uint8_t kVendorSpecific = 0x80;  // Fast DDS's statistics module appends one
constexpr uint8_t kSpdpWriter[4] = {0x00, 0x01, 0x00, 0xc2};

uint64_t fnv1a(uint64_t hash, const uint8_t* data, uint32_t size) {
  for (uint32_t i = 0; i < size; ++i) {
    hash = (hash ^ data[i]) * 0x100000001b3ull;
  }
  return hash;
}

}  // namespace

void AnnouncementGate::heardFrom(uint32_t index, uint32_t incarnation) {
  auto [it, inserted] = heard_.try_emplace(index);
  if (inserted || it->second.incarnation != incarnation) {
    it->second.incarnation = incarnation;
    ++it->second.generation;
  }
}

bool AnnouncementGate::allow(uint64_t destination, std::optional<uint32_t> peer_index,
                             uint64_t content_hash, Clock::time_point now) {
  uint64_t generation = 0;
  if (peer_index) {
    if (auto it = heard_.find(*peer_index); it != heard_.end()) {
      generation = it->second.generation;
    }
  }
  auto [it, first] = sent_.try_emplace(destination);
  Sent& last = it->second;
  const bool pass = first || last.content_hash != content_hash ||
                    last.heard_generation != generation || now - last.at >= min_interval_;
  if (!pass) {
    ++suppressed_;
    return false;
  }
  last = Sent{content_hash, generation, now};
  ++passed_;
  return true;
}

std::optional<uint64_t> spdpAnnouncementHash(const uint8_t* data, uint32_t size) {
  if (data == nullptr || size < kHeaderSize || std::memcmp(data, "RTPS", 4) != 0) {
    return std::nullopt;
  }
  uint64_t hash = 0xcbf29ce484222325ull;
  bool any_data = false;
  uint32_t at = kHeaderSize;
  while (at + 4 <= size) {
    const uint8_t id = data[at];
    const bool little = (data[at + 1] & 0x01) != 0;
    const uint32_t length = little ? uint32_t{data[at + 2]} | (uint32_t{data[at + 3]} << 8)
                                   : (uint32_t{data[at + 2]} << 8) | uint32_t{data[at + 3]};
    const uint32_t end = length == 0 ? size : at + 4 + length;
    if (end > size) {
      return std::nullopt;
    }
    if (id == kData) {
      // extraFlags (2), octetsToInlineQos (2), readerId (4), writerId (4)
      if (at + 4 + 12 > end || std::memcmp(data + at + 4 + 8, kSpdpWriter, 4) != 0) {
        return std::nullopt;
      }
      hash = fnv1a(hash, data + at, end - at);
      any_data = true;
    } else if (id != kInfoTimestamp && id != kInfoDestination && id != kPad &&
               id < kVendorSpecific) {
      return std::nullopt;
    }
    if (length == 0) {
      break;
    }
    at = end;
  }
  if (!any_data) {
    return std::nullopt;
  }
  return hash;
}

}  // namespace flip::transport::detail
